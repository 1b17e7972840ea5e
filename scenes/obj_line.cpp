#include "scenes/obj_line.h"

namespace pbgi::scenes {

std::vector<std::string> obj_words(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  for (char c : text) {
    if (c == '#') break;
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f') {
      if (!word.empty()) words.push_back(std::move(word));
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

std::vector<std::string> obj_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n' && text[i] != '\r') continue;
    lines.push_back(text.substr(start, i - start));
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    start = i + 1;
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

int obj_index(const ObjLine& line, const std::string& text, int count, const char* what, const char* counted) {
  const ObjLine one{line.source, line.number, {text}};
  const int index = one.number_at<int>(0, what);
  if (index == 0) line.fail(std::string(what) + " 0 (OBJ indices start at 1)");
  const long long resolved = index > 0 ? index - 1LL : static_cast<long long>(count) + index;
  if (resolved < 0 || resolved >= count)
    line.fail(std::string(what) + " " + std::to_string(index) + " is out of range (" + std::to_string(count) + " " + counted +
              " so far)");
  return static_cast<int>(resolved);
}

}  // namespace pbgi::scenes
