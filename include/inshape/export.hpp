// inshape/export.hpp - symbol visibility. The libraries are built with hidden visibility
// (-fvisibility=hidden); what a public header declares with INSHAPE_API is exported. On ELF one
// attribute serves both building and using the library, shared or static.
#pragma once

#if defined(_WIN32)
#define INSHAPE_API
#else
#define INSHAPE_API __attribute__((visibility("default")))
#endif
