#pragma once
// The report's document model: blocks (headings, text, tables, images, code) rendered identically
// into Markdown (README.md) and HTML (index.html). Text is Markdown inline: `code`, **bold**, _italic_.
#include <string>
#include <vector>

namespace storm::reports::report {

// The document: blocks rendered identically into Markdown and HTML.
struct Block {
  enum Kind { heading, text, table, image, code } kind = text;
  int level = 2;
  std::string body;                            // heading / text (Markdown inline: `code`, **bold**) / code
  std::vector<std::string> header;             // table
  std::vector<std::vector<std::string>> rows;  // table cells, "**x**" best, "_x_" second
  std::string file;                            // image
  bool numeric = true;                         // table: columns after the first right-aligned
  static Block make(Kind k, std::string body, int level = 2) {
    Block b;
    b.kind = k, b.body = std::move(body), b.level = level;
    return b;
  }
  static Block make_table(std::vector<std::string> header) {
    Block b = make(table, "");
    b.header = std::move(header);
    return b;
  }
};

/// The whole document as Markdown / as a standalone HTML page.
std::string markdown(const std::vector<Block>& doc);
std::string html(const std::vector<Block>& doc, const std::string& title);

}  // namespace storm::reports::report
