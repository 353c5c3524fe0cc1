/// \file
/// XML text escaping, shared by the writers of XML files (io's .vtp meshes, render's SVG plots).
///
/// Inputs: text. Outputs: the text with & < > " as entities. Throws: nothing. Cost: linear.
#pragma once

#include <string>
#include <string_view>

namespace reebshape {

/// `text` safe inside an XML attribute value or element.
inline std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace reebshape
