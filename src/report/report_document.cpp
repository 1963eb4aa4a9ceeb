#include "report/report_document.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace millopt::report {

namespace {

std::string escape_html(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string escape_cell(const std::string& s) {  // a '|' would end a Markdown cell
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c == '\n' ? ' ' : c);
  return o;
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], table[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {table[v >> 18], table[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], '='};
  }
  return out;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void ReportDocument::heading(const std::string& text) { blocks_.push_back({Kind::heading, text, {}, {}}); }
void ReportDocument::paragraph(const std::string& text) { blocks_.push_back({Kind::paragraph, text, {}, {}}); }
void ReportDocument::warning(const std::string& text) { blocks_.push_back({Kind::warning, text, {}, {}}); }
void ReportDocument::bullets(const std::vector<std::string>& items) { blocks_.push_back({Kind::bullets, {}, {}, {items}}); }
void ReportDocument::preformatted(const std::string& text) { blocks_.push_back({Kind::preformatted, text, {}, {}}); }
void ReportDocument::figure(const std::string& file, const std::string& caption) {
  blocks_.push_back({Kind::figure, file, caption, {}});
}
void ReportDocument::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  Block b{Kind::table, {}, {}, {header}};
  b.rows.insert(b.rows.end(), rows.begin(), rows.end());
  blocks_.push_back(std::move(b));
}

std::string ReportDocument::markdown(const std::string& dir) const {
  std::ostringstream o;
  o << "# " << title_ << "\n\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::heading: o << "## " << b.text << "\n\n"; break;
      case Kind::paragraph: o << b.text << "\n\n"; break;
      case Kind::warning: o << "**" << b.text << "**\n\n"; break;
      case Kind::bullets:
        for (const auto& item : b.rows.front()) o << "- " << item << "\n";
        o << "\n";
        break;
      case Kind::preformatted: o << "```\n" << b.text << (b.text.ends_with('\n') ? "" : "\n") << "```\n\n"; break;
      case Kind::figure:
        if (!b.text.empty() && std::filesystem::exists(dir + "/" + b.text)) o << "![" << b.caption << "](" << b.text << ")\n\n*" << b.caption << "*\n\n";
        break;
      case Kind::table: {
        for (std::size_t r = 0; r < b.rows.size(); ++r) {
          o << "|";
          for (const auto& c : b.rows[r]) o << ' ' << escape_cell(c) << " |";
          o << "\n";
          if (r == 0) {
            o << "|";
            for (std::size_t c = 0; c < b.rows[0].size(); ++c) o << "---|";
            o << "\n";
          }
        }
        o << "\n";
        break;
      }
    }
  }
  return o.str();
}

std::string ReportDocument::html(const std::string& dir) const {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape_html(title_) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
       "table{border-collapse:collapse;margin:1em 0;font-size:0.9em}td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}"
       "td:nth-child(-n+2),th:nth-child(-n+2){text-align:left}"
       "th{background:#eee}figure{margin:1.5em 0}img{max-width:100%}figcaption{font-style:italic;color:#444}"
       "pre{background:#f6f6f6;padding:0.8em;overflow-x:auto;font-size:0.85em}.warning{font-weight:bold;color:#a00}</style>\n"
       "</head><body>\n<h1>" << escape_html(title_) << "</h1>\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::heading: o << "<h2>" << escape_html(b.text) << "</h2>\n"; break;
      case Kind::paragraph: o << "<p>" << escape_html(b.text) << "</p>\n"; break;
      case Kind::warning: o << "<p class=\"warning\">" << escape_html(b.text) << "</p>\n"; break;
      case Kind::bullets:
        o << "<ul>\n";
        for (const auto& item : b.rows.front()) o << "<li>" << escape_html(item) << "</li>\n";
        o << "</ul>\n";
        break;
      case Kind::preformatted: o << "<pre>" << escape_html(b.text) << "</pre>\n"; break;
      case Kind::figure: {
        const std::string path = dir + "/" + b.text;
        if (b.text.empty() || !std::filesystem::exists(path)) break;  // not drawn (no gnuplot)
        o << "<figure><img alt=\"" << escape_html(b.caption) << "\" src=\"data:image/png;base64," << base64(read_bytes(path))
          << "\"><figcaption>" << escape_html(b.caption) << "</figcaption></figure>\n";
        break;
      }
      case Kind::table: {
        o << "<table>\n";
        for (std::size_t r = 0; r < b.rows.size(); ++r) {
          o << "<tr>";
          for (const auto& c : b.rows[r]) o << (r == 0 ? "<th>" : "<td>") << escape_html(c) << (r == 0 ? "</th>" : "</td>");
          o << "</tr>\n";
        }
        o << "</table>\n";
        break;
      }
    }
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace millopt::report
