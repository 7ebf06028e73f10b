// rt_message.h - an error message made of text a user gave (a scene's keys
// and names, a flag's value) as one readable line.
#ifndef RT_MESSAGE_H
#define RT_MESSAGE_H

#include <string>

namespace rtsim {

// Control bytes become '?', so a key with a newline cannot break the line; a
// word (a JSON pointer, a quoted name, a flag's argument) longer than 80
// bytes comes from a key or name of great length and is cut to its first 60
// bytes (at a UTF-8 character boundary), "...", its closing quote, and its
// length: `"xxx..." (5002 bytes)`.
std::string message_line(const std::string &text);

}  // namespace rtsim

#endif
