#pragma once
// A CSV table as runs.csv is written (harness/sweep_results.cpp: a cell quoted when it holds , " or
// a newline), read back: by compare, and for the summary of a reference that keeps no run records.
#include <string>
#include <vector>

namespace sa {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // the data rows in file order; blank lines skipped
  bool open_quote = false;                     // the text ends inside a quoted cell: cut off
};

// The table in the file at path (RuntimeError if it cannot be read). A UTF-8 byte-order mark and
// CRLF line ends, as a spreadsheet may save them, are read as the plain text.
CsvTable csv_table_read(const std::string& path);

}  // namespace sa
