#pragma once
// A report as a list of blocks (headings, paragraphs, tables, figures, preformatted text),
// rendered twice: as Markdown beside its PNG files, and as one self-contained HTML page with the
// figures embedded (data URIs), so the page can be mailed or archived on its own.
#include <string>
#include <vector>

namespace millopt::report {

class ReportDocument {
 public:
  explicit ReportDocument(std::string title) : title_(std::move(title)) {}

  void heading(const std::string& text);
  void paragraph(const std::string& text);
  void warning(const std::string& text);  // set off in bold (partial runs, illustrative calibrations)
  void bullets(const std::vector<std::string>& items);
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  // `file` relative to the report's directory; left out of both renderings when it does not exist.
  void figure(const std::string& file, const std::string& caption);
  void preformatted(const std::string& text);

  std::string markdown(const std::string& dir) const;
  std::string html(const std::string& dir) const;

 private:
  enum class Kind { heading, paragraph, warning, bullets, table, figure, preformatted };
  struct Block {
    Kind kind;
    std::string text, caption;
    std::vector<std::vector<std::string>> rows;  // tables: the header first; bullets: one row of items
  };
  std::string title_;
  std::vector<Block> blocks_;
};

}  // namespace millopt::report
