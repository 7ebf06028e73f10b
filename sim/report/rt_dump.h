// rt_dump.h - what `rtsim --dump-hits` and `--dump-geometry` write
// (docs/reports.md, "Hit dumps" and "Geometry dumps").
//
//   rtsim::HitDump d;
//   std::string e = d.open("out/hits.rthd", header);   // writes the header
//   d.add(ray_rec, hit_rec, info, cycles);              // per ray, as launches complete
//   d.flush();                                          // e.g. after each pass
//   e = d.close();                                      // "" or the first write error
//
// The hit dump is streamed: records collect in a buffer of whole records
// that is written out when it fills, at flush() and at close(), so the file
// holds a whole number of records after each write, and the records of the
// launches done so far when a run stops early. The layout and the reader:
// rt_hit_dump.h.
#ifndef RT_DUMP_H
#define RT_DUMP_H

#include <cstdint>
#include <string>
#include <vector>

#include "rt_hal.h"
#include "rt_hit_dump.h"

namespace rtsim {

class HitDump {
  public:
    HitDump() = default;
    HitDump(const HitDump &) = delete;
    HitDump &operator=(const HitDump &) = delete;
    ~HitDump();

    // Creates (or truncates) `path` and writes the header (its magic,
    // version and sizes are set here). "" or "cannot write PATH: REASON".
    std::string open(const std::string &path, rt_hit_dump_header header);
    // One ray: its 32-byte ray and hit records, what the firmware said of it
    // and its cycles. After a write error the records are dropped (error()).
    void add(const uint8_t ray_rec[32], const uint8_t hit_rec[32], const rt_hal_ray_info &info,
             uint32_t cycles);
    void flush();
    // Flushes and closes; "" or the first write error.
    std::string close();
    const std::string &error() const { return error_; }
    uint64_t records() const { return records_; }

  private:
    int fd_ = -1;
    std::string path_, error_;
    std::vector<uint8_t> buf_;
    uint64_t records_ = 0;
    void write_all(const uint8_t *p, size_t n);
};

// The scene's triangles (9 floats each, LoadedScene::tris) as one mesh in
// `path`, through assimp's exporter: Wavefront OBJ without a material file
// for a name ending in .obj, binary little-endian PLY for .ply; one vertex
// per triangle corner, the faces in the scene's order. Written atomically.
// "" or one line naming the file and the problem.
std::string write_geometry(const std::string &path, const std::vector<float> &tris);

}  // namespace rtsim

#endif  // RT_DUMP_H
