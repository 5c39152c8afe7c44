// Queries on parsed SVG documents, shared by the tests that check drawings.
#pragma once

#include <tinyxml2.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace synth::test_util {

// The numbers in an attribute value such as "1 2.5;3,4".
inline std::vector<double> Numbers(std::string text) {
  std::replace(text.begin(), text.end(), ';', ' ');
  std::replace(text.begin(), text.end(), ',', ' ');
  std::istringstream in(text);
  std::vector<double> values;
  double v = 0;
  while (in >> v) values.push_back(v);
  return values;
}

// Every element under `root` (depth first) for which `keep` is true.
template <typename Keep>
void Collect(const tinyxml2::XMLElement* root, Keep keep,
             std::vector<const tinyxml2::XMLElement*>* found) {
  for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    if (keep(e)) found->push_back(e);
    Collect(e, keep, found);
  }
}

// Elements whose class list starts with `cls` ("link" matches "link" and "link ground").
inline std::vector<const tinyxml2::XMLElement*> WithClass(const tinyxml2::XMLElement* root,
                                                          const std::string& cls) {
  std::vector<const tinyxml2::XMLElement*> found;
  Collect(
      root,
      [&cls](const tinyxml2::XMLElement* e) {
        const char* c = e->Attribute("class");
        if (c == nullptr) return false;
        std::istringstream words(c);
        std::string first;
        words >> first;
        return first == cls;
      },
      &found);
  return found;
}

// Elements with the tag `name`.
inline std::vector<const tinyxml2::XMLElement*> Named(const tinyxml2::XMLElement* root,
                                                      const std::string& name) {
  std::vector<const tinyxml2::XMLElement*> found;
  Collect(
      root, [&name](const tinyxml2::XMLElement* e) { return name == e->Name(); }, &found);
  return found;
}

}  // namespace synth::test_util
