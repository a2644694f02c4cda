#include "harness/csv_table.hpp"

#include "harness/atomic_file.hpp"

namespace sa {

CsvTable csv_table_read(const std::string& path) {
  CsvTable t;
  std::string text = read_text(path);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, first = true;
  const auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (first) t.header = row;
    else if (!(row.size() == 1 && row[0].empty())) t.rows.push_back(row);
    first = false;
    row.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      end_row();
    } else if (c != '\r') {
      cell += c;
    }
  }
  if (!cell.empty() || !row.empty()) end_row();
  t.open_quote = quoted;
  return t;
}

}  // namespace sa
