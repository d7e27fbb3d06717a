// report_json: the --json output of sg-quality, schema "surfgrid-quality" version 1, specified
// in docs/quality-report.md (fields are only ever added, never renamed, within a version).
//
// In: a QualityReport. Out: the JSON text (2-space indented, doubles with 17 significant digits,
// NaN/inf as null). noexcept apart from allocation. Cost: O(metrics x grids + listed cells).
// See also: quality_report.h, docs/quality-report.md.
#pragma once

#include "surfgrid/quality/quality_report.h"

#include <string>

namespace sg::quality {

std::string json_report(const QualityReport& report);

} // namespace sg::quality
