#include "cli/batch.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/error.h"

namespace pbgi::cli {

std::vector<std::string> split_job_line(const std::string& line) {
  std::vector<std::string> args;
  std::string current;
  bool in_arg = false;
  char quote = 0;
  for (char c : line) {
    if (quote != 0) {
      if (c == quote) quote = 0;
      else current += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_arg = true;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      if (in_arg) args.push_back(std::move(current));
      current.clear();
      in_arg = false;
    } else {
      current += c;
      in_arg = true;
    }
  }
  if (quote != 0) throw InputError(std::string("unterminated ") + quote + " quote");
  if (in_arg) args.push_back(std::move(current));
  return args;
}

std::vector<BatchJob> read_batch_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot read the batch file: " + std::strerror(errno));
  std::vector<BatchJob> jobs;
  std::string text;
  for (int line = 1; std::getline(file, text); ++line) {
    const std::size_t first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    BatchJob job;
    job.line = line;
    try {
      job.args = split_job_line(text);
    } catch (const InputError& e) {
      job.error = e.what();
    }
    jobs.push_back(std::move(job));
  }
  if (file.bad()) throw InputError(path + ": cannot read the batch file: " + std::strerror(errno));
  return jobs;
}

}  // namespace pbgi::cli
