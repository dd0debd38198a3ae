// The module's src/io/shaper_file.cpp, compiled without file access (web/CMakeLists.txt): the module
// has no file system (-sFILESYSTEM=0), so the reader of @FILE specs refuses at once with the library's
// "@FILE: cannot read the file", as opening would, and std::ifstream and std::filesystem stay out of
// the wasm (with them, libc++'s streams and locales: ~70 kB of code; docs/performance.md, "Web module
// size"). The gtest program, which runs under node with the real file system, compiles the file itself.
#define INSHAPE_NO_FILE_SYSTEM
#include "io/shaper_file.cpp"
