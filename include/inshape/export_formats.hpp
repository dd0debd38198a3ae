// inshape/export_formats.hpp - the export formats (C99, IEC 61131-3 Structured Text with PLCopen XML, JSON) and the files each writes (inshape::export).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "inshape/export_description.hpp"

namespace inshape {

struct ExportedFile {
  std::string filename;
  std::string contents;
};
enum class ExportFormat { kC, kStructuredText, kJson };
// The ST test bench: kPortable, PROGRAM NAME_TEST in the portable subset (Done, Failures); kTcUnit,
// FUNCTION_BLOCK FB_NAME_Test EXTENDS TcUnit.FB_TestSuite (TcUnit's TEST / AssertEquals_LREAL /
// TEST_FINISHED; an OOP extension, for TwinCAT with the TcUnit library), the same trace and vectors.
enum class StTestBench { kPortable, kTcUnit };
// kC: NAME.h, NAME.c, NAME_test.c (the bench: exits non-zero on a mismatch beyond 1e-9);
// kStructuredText: NAME.st, NAME.xml (PLCopen TC6 XML), and NAME_test.st (PROGRAM NAME_TEST) or,
// with StTestBench::kTcUnit, FB_NAME_Test.st;
// kJson: NAME.json.
std::vector<ExportedFile> export_filter(const FilterDescription& d, ExportFormat format,
                                        StTestBench st_bench = StTestBench::kPortable);
ExportFormat export_format_from_name(std::string_view name);  // "c", "st", "json"; throws otherwise
StTestBench st_test_bench_from_name(std::string_view name);   // "portable", "tcunit"; throws otherwise

}  // namespace inshape
