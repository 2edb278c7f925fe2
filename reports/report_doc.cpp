#include "reports/report_doc.hpp"

#include <fmt/format.h>

namespace storm::reports::report {

namespace {
std::string html_escape(const std::string& s) {
  std::string o;
  for (const char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

/// Markdown inline (`code`, **bold**, _italic_) to HTML.
std::string inline_html(const std::string& s) {
  std::string o, e = html_escape(s);
  bool code = false, bold = false, ital = false;
  for (size_t i = 0; i < e.size(); ++i) {
    if (!code && e[i] == '[') {  // a link: [text](target)
      const size_t close = e.find("](", i), end = close == std::string::npos ? close : e.find(')', close);
      if (end != std::string::npos) {
        o += fmt::format("<a href=\"{}\">{}</a>", e.substr(close + 2, end - close - 2), e.substr(i + 1, close - i - 1));
        i = end;
        continue;
      }
    }
    if (e[i] == '`') {
      o += code ? "</code>" : "<code>", code = !code;
    } else if (!code && e.compare(i, 2, "**") == 0) {
      o += bold ? "</b>" : "<b>", bold = !bold, ++i;
    } else if (!code && e[i] == '_' && (ital || i == 0 || e[i - 1] == ' ' || e[i - 1] == '(') &&
               (ital || (i + 1 < e.size() && e[i + 1] != ' '))) {
      o += ital ? "</i>" : "<i>", ital = !ital;
    } else {
      o += e[i];
    }
  }
  return o;
}

}  // namespace

std::string markdown(const std::vector<Block>& doc) {
  std::string o;
  for (const auto& b : doc) {
    switch (b.kind) {
      case Block::heading: o += std::string(static_cast<size_t>(b.level), '#') + " " + b.body + "\n\n"; break;
      case Block::text: o += b.body + "\n\n"; break;
      case Block::code: o += "```\n" + b.body + (b.body.empty() || b.body.back() == '\n' ? "" : "\n") + "```\n\n"; break;
      case Block::image: o += fmt::format("![{}]({})\n\n*{}*\n\n", b.body, b.file, b.body); break;
      case Block::table: {
        o += "|";
        for (const auto& h : b.header) o += " " + h + " |";
        o += "\n|";
        for (size_t i = 0; i < b.header.size(); ++i) o += i == 0 || !b.numeric ? "---|" : "---:|";
        o += "\n";
        for (const auto& r : b.rows) {
          o += "|";
          for (const auto& c : r) o += " " + c + " |";
          o += "\n";
        }
        o += "\n";
        break;
      }
    }
  }
  return o;
}

std::string html(const std::vector<Block>& doc, const std::string& title) {
  std::string o = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  html_escape(title) +
                  "</title>\n<style>\nbody{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
                  "color:#222}\ntable{border-collapse:collapse;margin:0.5em 0 1.5em}\nth,td{border:1px solid #bbb;"
                  "padding:2px 8px;text-align:right}\nth:first-child,td:first-child{text-align:left}\n"
                  "table.text td{text-align:left}\nth{background:#eee}\nimg{max-width:100%}\npre{background:#f6f6f6;padding:0.6em;overflow-x:auto}\n"
                  "figcaption{font-style:italic;color:#555}\n</style>\n</head>\n<body>\n";
  for (const auto& b : doc) {
    switch (b.kind) {
      case Block::heading: o += fmt::format("<h{0}>{1}</h{0}>\n", b.level, inline_html(b.body)); break;
      case Block::text: o += "<p>" + inline_html(b.body) + "</p>\n"; break;
      case Block::code: o += "<pre>" + html_escape(b.body) + "</pre>\n"; break;
      case Block::image:
        o += fmt::format("<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n", b.file,
                         html_escape(b.body), html_escape(b.body));
        break;
      case Block::table: {
        o += b.numeric ? "<table>\n<tr>" : "<table class=\"text\">\n<tr>";
        for (const auto& h : b.header) o += "<th>" + inline_html(h) + "</th>";
        o += "</tr>\n";
        for (const auto& r : b.rows) {
          o += "<tr>";
          for (const auto& c : r) o += "<td>" + inline_html(c) + "</td>";
          o += "</tr>\n";
        }
        o += "</table>\n";
        break;
      }
    }
  }
  return o + "</body>\n</html>\n";
}


}  // namespace storm::reports::report
