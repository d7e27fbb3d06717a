// xml_escaped: text made safe inside XML/HTML character data and quoted attribute values
// (& < > " ' become entities). Used by the VTK XML writer and the HTML quality report.
#pragma once

#include <string>

namespace sg {

std::string xml_escaped(const std::string& text);

} // namespace sg
