// Internal: the printers of inshape export, each reading only the FilterDescription.
#pragma once

#include <string>

#include "inshape/filter_export.hpp"

namespace inshape::detail {

std::string print_c_header(const FilterDescription& d);
std::string print_c_source(const FilterDescription& d);
// Hoisting (d.hoisting): the same with run-time retuning.
std::string print_c_header_hoist(const FilterDescription& d);
std::string print_c_source_hoist(const FilterDescription& d);
std::string print_st(const FilterDescription& d);
std::string print_plcopen_xml(const FilterDescription& d);
std::string print_json(const FilterDescription& d);
std::string print_c_bench(const FilterDescription& d);
std::string print_st_bench(const FilterDescription& d);
// The header comment shared by every output: what was configured.
std::string describe_text(const FilterDescription& d, const char* line_prefix);

}  // namespace inshape::detail
