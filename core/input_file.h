// Input files as the loaders open them: one check of what a path names, with the error a user
// sees for each way it can be wrong, and the whole of a text file.
#pragma once

#include <string>

namespace pbgi {

// InputError "PATH: no such file", "PATH: is a folder, not a scene file" or "PATH: not a
// regular file" unless `path` names a regular file.
void require_input_file(const std::string& path);

// The whole of a file (require_input_file first), or InputError "PATH: cannot read the file" /
// "PATH: read error".
std::string read_text_file(const std::string& path);

}  // namespace pbgi
