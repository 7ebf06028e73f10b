// fuzz_main.cpp - runs the fuzz target (fuzz_scene.cpp) on files without
// libFuzzer: each argument is a file or a directory of files (the regression
// corpus, tests/fuzz/corpus/), fed to LLVMFuzzerTestOneInput in name order.
// The target aborts on a broken loader contract, the sanitizers on a memory or
// undefined-behaviour error; this prints one line per input and fails when it
// ran none.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
    std::vector<std::string> files;
    for (int i = 1; i < argc; i++) {
        struct stat st;
        if (::stat(argv[i], &st) != 0) {
            std::fprintf(stderr, "fuzz_main: %s: not found\n", argv[i]);
            return 1;
        }
        if (!S_ISDIR(st.st_mode)) {
            files.push_back(argv[i]);
            continue;
        }
        DIR *d = ::opendir(argv[i]);
        std::vector<std::string> here;
        while (dirent *e = d ? ::readdir(d) : nullptr)
            if (e->d_name[0] != '.') here.push_back(std::string(argv[i]) + "/" + e->d_name);
        if (d) ::closedir(d);
        std::sort(here.begin(), here.end());
        files.insert(files.end(), here.begin(), here.end());
    }
    size_t ran = 0;
    for (const std::string &f : files) {
        std::ifstream in(f, std::ios::binary);
        std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (!in.eof() && in.fail()) {
            std::fprintf(stderr, "fuzz_main: cannot read %s\n", f.c_str());
            return 1;
        }
        const int rc = LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t *>(bytes.data()), bytes.size());
        if (rc != 0) {
            std::fprintf(stderr, "fuzz_main: %s: the target returned %d\n", f.c_str(), rc);
            return 1;
        }
        std::printf("fuzz_main: %s (%zu bytes): ok\n", f.c_str(), bytes.size());
        ran++;
    }
    if (ran == 0) {
        std::fprintf(stderr, "fuzz_main: no inputs\n");
        return 1;
    }
    std::printf("fuzz_main: %zu inputs, %zu passed\n", ran, ran);
    return 0;
}
