// inshape/filter_export.hpp - a configured operator filter written out as self-contained code for a
// controller: C99 (NAME.h/NAME.c), IEC 61131-3 Structured Text (+ PLCopen XML), or JSON tables.
//
// One internal description (FilterDescription: the digitized tap tables exactly as the C++
// OperatorFilter holds them, its capacity, ring size and policy parameters) is the single source the
// printers read. The generated code is the algorithm of src/core/filter.cpp, drive limits (clamping)
// included: for a filter that is never retuned (no switch in flight, no pending retune), or, with a
// hoisting range (C only), with retune() and a run-time digitizer. The arithmetic is written in the
// same order, so with IEEE doubles and no FMA contraction it gives the C++ filter's numbers (the
// tests compare them on 1e6 samples to 1e-12).
// docs/deploy.md shows how to use the output.
//
// An umbrella: each concept has its own header, included here.
#pragma once

#include "inshape/export_bench.hpp"        // TestBench, bench_command
#include "inshape/export_hoisting.hpp"     // HoistRange, hoist_grid, hoisting_config, hoisting_prepare
#include "inshape/export_description.hpp"  // FilterDescription, TapTable, describe_filter, describe_hoisting_filter
#include "inshape/export_formats.hpp"      // export_filter, ExportFormat, StTestBench, ExportedFile
