// Tabular output of the listing commands (runs, trials): an aligned table for people,
// CSV for spreadsheets, JSON for programs (--format table|csv|json; README.md, "Usage").
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace teamtune::app {

enum class OutputFormat { kTable, kCsv, kJson };

struct Column {
  std::string name;
  int decimals = -1;         // table: digits after the point for non-integers; -1 keeps JSON's shortest form
  std::size_t cut = 0;       // table: strings longer than this are cut (times to the second, keeping a final Z); 0 keeps all
  bool in_table = true;      // false: only in CSV and JSON, where width does not matter
};

// Cells are JSON values (null, bool, number, string), so JSON output keeps their types
// and CSV output keeps full precision; null prints as "-" in a table and as an empty
// CSV field.
struct Tabular {
  std::vector<Column> columns;
  std::vector<std::vector<nlohmann::ordered_json>> rows;
};

// An absent value is a null cell.
template <typename T>
nlohmann::ordered_json cell(const std::optional<T>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

// --format table|csv|json; `format` must outlive parsing.
void add_format_option(CLI::App& sub, std::string& format);
OutputFormat parse_format(const std::string& format);

void print_tabular(std::ostream& out, const Tabular& table, OutputFormat format);

// The rows as a JSON array of objects keyed by column name.
nlohmann::ordered_json tabular_json(const Tabular& table);

}  // namespace teamtune::app
