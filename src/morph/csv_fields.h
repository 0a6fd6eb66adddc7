// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The morph module's CSV readers (Live Link Face takes, markers) share this: the text line by line
// (LF or CRLF, a UTF-8 byte order mark skipped, blank lines skipped, each with its 1-based number)
// and a line's comma-separated fields, each trimmed of spaces and tabs, with its 1-based column (for
// errors that point at them).
#include <string_view>
#include <vector>

namespace kinema::morph::detail {

struct CsvField {
  std::string_view text;
  std::size_t column;  // 1-based, where the trimmed text starts
};

/// The next non-blank line of `text` from `pos` (both advanced; `line_number` counts every line read);
/// false at the end.
inline bool next_csv_line(std::string_view text, std::size_t& pos, std::size_t& line_number, std::string_view& line) {
  if (pos == 0 && text.starts_with("\xEF\xBB\xBF")) pos = 3;  // a UTF-8 byte order mark (spreadsheets write one)
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") != std::string_view::npos) return true;
  }
  return false;
}

inline std::vector<CsvField> split_csv_line(std::string_view line) {
  std::vector<CsvField> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      std::string_view f = line.substr(start, i - start);
      std::size_t lead = 0;
      while (lead < f.size() && (f[lead] == ' ' || f[lead] == '\t')) ++lead;
      f.remove_prefix(lead);
      while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
      out.push_back({f, start + lead + 1});
      start = i + 1;
    }
  }
  return out;
}

}  // namespace kinema::morph::detail
