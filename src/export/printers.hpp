// Internal: the printers of inshape export, each reading only the FilterDescription.
#pragma once

#include <string>

#include "inshape/filter_export.hpp"

namespace inshape::detail {

// NAME.h / NAME.c; with d.hoisting the same templates with their run-time retuning sections.
std::string print_c_header(const FilterDescription& d);
std::string print_c_source(const FilterDescription& d);
std::string print_st(const FilterDescription& d);
std::string print_plcopen_xml(const FilterDescription& d);
std::string print_json(const FilterDescription& d);
std::string print_c_bench(const FilterDescription& d);
std::string print_st_bench(const FilterDescription& d, bool tcunit = false);  // tcunit: FB_NAME_Test (TcUnit suite)
// Before an ST export: every real literal of the block and its benches fits single precision (what
// MatIEC, the compiler of Beremiz and OpenPLC, reads); else an InvalidArgument naming the input.
void check_st_literals(const FilterDescription& d);
// The header comment shared by every output: what was configured.
std::string describe_text(const FilterDescription& d, const char* line_prefix);

}  // namespace inshape::detail
