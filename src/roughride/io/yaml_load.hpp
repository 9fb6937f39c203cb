// The one loader of YAML documents (model files, their expanded templates,
// study files). Before yaml-cpp builds a tree, the text's events are read
// once to bound and check what the tree would be:
//   - aliases are counted at the size of what they stand for, and the whole
//     document may expand to at most kMaxYamlNodes nodes: a kilobyte of
//     nested anchors (a "billion laughs") would otherwise make every walk of
//     the tree take hours, since yaml-cpp shares an aliased node and each
//     reader of the tree visits it once per alias;
//   - no control character but tab, CR and LF (a NUL inside a scalar would
//     end it early inside yaml-cpp: "25\\0" + "0" would read as 25);
//   - every key is a scalar, and no mapping has the same key twice (YAML
//     lets the last one win silently; roughride refuses).
// Only the first document is read, as yaml-cpp's Load does. Errors are
// InputError(file, line, field) naming the dotted field ("bodies.cab.mass",
// "runs[2].speed"). Private to the library: not under include/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

namespace roughride::detail {

// About 300 times the nodes of the largest built-in model; a 16 MiB file of
// short scalars holds fewer than 4 million.
constexpr std::size_t kMaxYamlNodes = 2'000'000;

// `what` names the document in messages ("model file", "study").
YAML::Node load_yaml(const std::string& text, const std::string& file, const std::string& what);

}  // namespace roughride::detail
