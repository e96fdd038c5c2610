// A folder name from outside, refused unless it is one plain folder.
#include "base/folder_name.h"

#include <stdexcept>

namespace rgbt::base {

void check_folder_name(const std::string& name, const std::string& what) {
  const bool shaped = !name.empty() && name.size() <= 64 && name.front() != '.' &&
                      name.find_first_not_of(
                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                          "0123456789._-") == std::string::npos;
  if (!shaped)
    throw std::invalid_argument("name: \"" + name + "\" is not a " + what +
                                " name (1 to 64 letters, digits, '.', '_' or '-', not starting "
                                "with '.')");
}

}  // namespace rgbt::base
