// --batch FILE: many renders in one process (a golden suite pays start-up once, not per image).
//
// One job per line: the arguments of one `pbgi` command line, split at spaces and tabs; '...'
// or "..." keeps spaces inside one argument. Blank lines and lines whose first non-blank
// character is '#' are skipped. The options given on the command line besides --batch come
// before every job's own (a later option overrides an earlier one), e.g. `--threads 1`.
#pragma once

#include <string>
#include <vector>

namespace pbgi::cli {

struct BatchJob {
  int line = 0;  // 1-based line number in the file
  std::vector<std::string> args;
  std::string error;  // why the line could not be split (then args is empty)
};

// Splits one job line. Throws InputError("unterminated quote") for an open quote.
std::vector<std::string> split_job_line(const std::string& line);

// The jobs of `path`, a line that cannot be split among them with its error. Throws InputError
// naming the file when it cannot be read.
std::vector<BatchJob> read_batch_file(const std::string& path);

}  // namespace pbgi::cli
