// rt_message.cpp - see rt_message.h.
#include "rt_message.h"

namespace rtsim {

std::string message_line(const std::string &text)
{
    const size_t kMaxWord = 80, kKeepWord = 60;
    std::string r;
    size_t i = 0;
    while (i < text.size()) {
        size_t j = text.find(' ', i);
        if (j == std::string::npos)
            j = text.size();
        std::string w = text.substr(i, j - i);
        for (char &c : w)
            if ((unsigned char)c < 0x20 || c == 0x7f)
                c = '?';
        if (w.size() > kMaxWord) {
            size_t keep = kKeepWord;
            while (keep > 0 && ((unsigned char)w[keep] & 0xc0) == 0x80)
                keep--;
            const bool quoted = w[0] == '"';
            const bool punct = w.back() == ':' || w.back() == ',';
            w = w.substr(0, keep) + "..." + (quoted ? "\"" : "") + " (" +
                std::to_string(j - i - (punct ? 1 : 0)) + " bytes)" + (punct ? w.substr(w.size() - 1) : "");
        }
        r += w;
        if (j < text.size())
            r += ' ';
        i = j + 1;
    }
    return r;
}

}  // namespace rtsim
