// repair_iges_columns: re-wrap IGES parameter data that runs into column 65.
//
// IGES 5.3 §2.2.4.4 reserves columns 1-64 of a Parameter (P) record for data and column 65 for a
// blank. Some writers (pyGeo, 2010-2013) put the last delimiter of each record into column 65;
// OpenCASCADE reads columns 1-64 only, so neighbouring numbers run together and no surface
// survives. This joins each entity's parameter text (columns 1-65), splits it into the same
// tokens (Hollerith strings kept whole), re-wraps them into columns 1-64 and renumbers the P
// records, the P pointers and line counts of the Directory (D) entries and the T record.
//
// In: the whole IGES text (records of 80 columns, any line ending). Out: the repaired text with
// "\n" line endings, or std::nullopt when no P record has data in column 65 (nothing to do) or
// the file is not laid out well enough to repair (then the caller reads it as it is).
// noexcept apart from allocation. Cost: linear in the file size.
// See also: import_step_iges.h (which warns when it used this).
#pragma once

#include <optional>
#include <string>

namespace sg::cad {

/// True when some P record has a non-blank character in column 65.
bool iges_has_column65_data(const std::string& text);

std::optional<std::string> repair_iges_columns(const std::string& text);

} // namespace sg::cad
