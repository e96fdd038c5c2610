// The one check of a folder name that comes from outside (a session, a dataset named from a
// browser): one folder below a root the rig writes under, never a path.
#pragma once

#include <string>

namespace rgbt::base {

// `name` as one folder below a root the server writes under (a session, a dataset): 1 to 64
// letters, digits, '.', '_' and '-', not starting with a dot; else std::invalid_argument naming
// the field `name` and what it was to be (`what`: "session").
void check_folder_name(const std::string& name, const std::string& what);

}  // namespace rgbt::base
