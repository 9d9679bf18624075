#include "app/tabular.h"

#include <algorithm>
#include <cstdio>

#include "base/text.h"

namespace teamtune::app {
namespace {

std::string table_cell(const nlohmann::ordered_json& cell, const Column& column) {
  if (cell.is_null()) return "-";
  if (cell.is_string()) {
    // a name can hold anything: a line break would split the row, an escape drive the terminal
    const std::string text = base::terminal_text(cell.get_ref<const std::string&>());
    if (column.cut == 0 || text.size() <= column.cut) return text;
    // a time cut to the second keeps its UTC marker: 2026-12-14T17:21:04.123Z -> ...:04Z
    return text.substr(0, column.cut) + (text.back() == 'Z' ? "Z" : "");
  }
  if (cell.is_number_float() && column.decimals >= 0) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", column.decimals, cell.get<double>());
    return text;
  }
  return cell.dump();
}

// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
std::string csv_field(const nlohmann::ordered_json& cell) {
  if (cell.is_null()) return "";
  const std::string text = cell.is_string() ? cell.get<std::string>() : cell.dump();
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void print_table(std::ostream& out, const Tabular& table) {
  std::vector<std::size_t> shown;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (table.columns[c].in_table) shown.push_back(c);
  }
  // each cell as shown, with its display width (measured once: padding needs it again)
  struct Shown {
    std::string text;
    std::size_t width = 0;
  };
  const auto shown_as = [](std::string text) {
    const std::size_t width = base::display_width(text);
    return Shown{std::move(text), width};
  };
  std::vector<std::vector<Shown>> cells;
  std::vector<std::size_t> widths;
  // a column of numbers (and absent values) is right-aligned; all absent is not numbers
  std::vector<bool> right(shown.size(), true);
  std::vector<bool> any_number(shown.size(), false);
  std::vector<Shown> header;
  for (std::size_t c : shown) {
    header.push_back(shown_as(table.columns[c].name));
    widths.push_back(header.back().width);
  }
  for (const auto& row : table.rows) {
    std::vector<Shown> line;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const nlohmann::ordered_json& cell = row[shown[i]];
      line.push_back(shown_as(table_cell(cell, table.columns[shown[i]])));
      widths[i] = std::max(widths[i], line.back().width);
      if (!cell.is_null() && !cell.is_number()) right[i] = false;
      if (cell.is_number()) any_number[i] = true;
    }
    cells.push_back(std::move(line));
  }
  for (std::size_t i = 0; i < shown.size(); ++i) right[i] = right[i] && any_number[i];
  auto print_line = [&](const std::vector<Shown>& line) {
    std::string text;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const std::string pad(widths[i] - line[i].width, ' ');
      text += (i == 0 ? "" : "  ") + (right[i] ? pad + line[i].text : line[i].text + pad);
    }
    text.erase(text.find_last_not_of(' ') + 1);
    out << text << '\n';
  };
  print_line(header);
  for (const auto& line : cells) print_line(line);
}

}  // namespace

void add_format_option(CLI::App& sub, std::string& format) {
  sub.add_option("--format", format, "Output: table (aligned, for people), csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
}

OutputFormat parse_format(const std::string& format) {
  if (format == "csv") return OutputFormat::kCsv;
  if (format == "json") return OutputFormat::kJson;
  return OutputFormat::kTable;
}

nlohmann::ordered_json tabular_json(const Tabular& table) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& row : table.rows) {
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (std::size_t c = 0; c < table.columns.size(); ++c) object[table.columns[c].name] = row[c];
    rows.push_back(std::move(object));
  }
  return rows;
}

void print_tabular(std::ostream& out, const Tabular& table, OutputFormat format) {
  switch (format) {
    case OutputFormat::kTable:
      print_table(out, table);
      return;
    case OutputFormat::kCsv: {
      std::string header;
      for (const Column& column : table.columns) header += (header.empty() ? "" : ",") + csv_field(column.name);
      out << header << '\n';
      for (const auto& row : table.rows) {
        std::string line;
        for (std::size_t c = 0; c < row.size(); ++c) line += (c == 0 ? "" : ",") + csv_field(row[c]);
        out << line << '\n';
      }
      return;
    }
    case OutputFormat::kJson:
      // stored text need not be UTF-8 (a damaged file, an older teamtune): shown as U+FFFD
      out << tabular_json(table).dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << '\n';
      return;
  }
}

}  // namespace teamtune::app
