#include "report/template/markdown_layout.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm-extension_api.h>
#include <cmark-gfm.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>

#include "compute/core/input_error.h"

namespace apsis::report {

FigureImage figure_image(Figure& figure) {
  FigureImage f;
  f.aspect = figure.height() / figure.width();
  f.pixels = figure.image();
  return f;
}

namespace {

// ---- inline text -------------------------------------------------------------------------

struct Piece {
  std::string text;
  FontFace face = FontFace::sans;
  Color color;
  bool space_before = false;  // a blank separates it from the previous piece
  bool hard_break = false;    // starts a new line
  double width = 0;
};

struct Line {
  std::vector<Piece> pieces;  // with x offsets in `xs`
  std::vector<double> xs;
  double width = 0;
};

struct InlineState {
  bool bold = false, italic = false;
};

FontFace face_of(const InlineState& s, bool code) {
  if (code) return FontFace::mono;
  if (s.bold) return FontFace::sans_bold;
  if (s.italic) return FontFace::sans_oblique;
  return FontFace::sans;
}

// Splits text into words; `pending_space` carries a blank across runs.
void add_words(std::vector<Piece>& out, const std::string& text, FontFace face, const Color& c,
               bool& pending_space) {
  size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ' ' || text[i] == '\t' || text[i] == '\n') {
      pending_space = true;
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\n') ++j;
    Piece p;
    p.text = text.substr(i, j - i);
    p.face = face;
    p.color = c;
    // Glue to the previous piece when there was no blank (e.g. "**Pc** 1e-4," keeps ",").
    p.space_before = pending_space;
    pending_space = false;
    out.push_back(std::move(p));
    i = j;
  }
}

void collect_inline(cmark_node* node, InlineState st, const Color& color, std::vector<Piece>& out,
                    bool& pending_space) {
  for (cmark_node* n = cmark_node_first_child(node); n; n = cmark_node_next(n)) {
    switch (cmark_node_get_type(n)) {
      case CMARK_NODE_TEXT:
        add_words(out, cmark_node_get_literal(n), face_of(st, false), color, pending_space);
        break;
      case CMARK_NODE_CODE:
        add_words(out, cmark_node_get_literal(n), face_of(st, true), color, pending_space);
        break;
      case CMARK_NODE_SOFTBREAK:
        pending_space = true;
        break;
      case CMARK_NODE_LINEBREAK: {
        Piece p;
        p.hard_break = true;
        out.push_back(p);
        pending_space = false;
        break;
      }
      case CMARK_NODE_STRONG: {
        InlineState s = st;
        s.bold = true;
        collect_inline(n, s, color, out, pending_space);
        break;
      }
      case CMARK_NODE_EMPH: {
        InlineState s = st;
        s.italic = true;
        collect_inline(n, s, color, out, pending_space);
        break;
      }
      default:
        collect_inline(n, st, color, out, pending_space);  // links, ...: their text
    }
  }
}

// Whether a piece must stay on the line of the one before it: glued to it (no blank between,
// "(" + "`code`" or "word" + ","), or after an opening bracket, which never ends a line.
bool stays_with_previous(const std::vector<Piece>& line, const Piece& p) {
  if (line.empty()) return false;
  if (!p.space_before) return true;
  const std::string& prev = line.back().text;
  return !prev.empty() && (prev.back() == '(' || prev.back() == '[');
}

std::vector<Line> wrap(PdfDocument& doc, std::vector<Piece> pieces, double size, double width) {
  std::vector<Line> lines(1);
  const double space = doc.text_width(FontFace::sans, size, " ");
  auto append = [&](Line& l, Piece p) {
    const double gap = l.pieces.empty() || !p.space_before ? 0 : space;
    l.xs.push_back(l.width + gap);
    l.width += gap + p.width;
    l.pieces.push_back(std::move(p));
  };
  for (Piece& p : pieces) {
    if (p.hard_break) {
      lines.emplace_back();
      continue;
    }
    p.width = doc.text_width(p.face, size, p.text);
    Line& cur = lines.back();
    const double gap = cur.pieces.empty() || !p.space_before ? 0 : space;
    if (!cur.pieces.empty() && cur.width + gap + p.width > width) {
      // Break at the last blank: pieces glued to this one move down with it, unless that would
      // empty the line (one unbreakable run longer than the line).
      size_t first = cur.pieces.size();
      Piece probe = p;
      while (first > 0) {
        std::vector<Piece> before(cur.pieces.begin(), cur.pieces.begin() + first);
        if (!stays_with_previous(before, probe)) break;
        probe = cur.pieces[first - 1];
        --first;
      }
      if (first == 0) first = cur.pieces.size();
      std::vector<Piece> moved(std::make_move_iterator(cur.pieces.begin() + first),
                               std::make_move_iterator(cur.pieces.end()));
      cur.pieces.resize(first);
      cur.xs.resize(first);
      cur.width = first == 0 ? 0 : cur.xs.back() + cur.pieces.back().width;
      lines.emplace_back();
      Line& next = lines.back();
      for (Piece& m : moved) append(next, std::move(m));
      append(next, std::move(p));
      continue;
    }
    append(cur, std::move(p));
  }
  if (lines.back().pieces.empty() && lines.size() > 1) lines.pop_back();
  return lines;
}

// ---- the layout engine -------------------------------------------------------------------

class Layout {
 public:
  Layout(PdfDocument& doc, const std::map<std::string, FigureImage>& figs, const LayoutStyle& st,
         const std::string& name)
      : doc_(doc), figs_(figs), st_(st), name_(name) {
    // Printed, smaller body text stops being readable: the floor wins over fitting a page.
    st_.body_size = std::max(st_.body_size * st_.scale, std::min(st_.body_size, st_.min_body_size));
    new_page();
  }

  void block(cmark_node* n, double indent = 0);
  void finish();

 private:
  double left() const { return st_.margin_left; }
  double content_width() const { return doc_.page_width() - st_.margin_left - st_.margin_right; }
  double bottom() const { return doc_.page_height() - st_.margin_bottom; }
  void new_page() {
    doc_.add_page();
    y_ = st_.margin_top;
    first_on_page_ = true;
  }
  void ensure(double h) {
    if (y_ + h > bottom() && !first_on_page_) new_page();
  }
  void space(double h) {
    if (!first_on_page_) y_ += h;
  }
  void draw_lines(const std::vector<Line>& lines, double x, double size, double width,
                  char align = 'l');
  std::vector<Line> paragraph_lines(cmark_node* para, double size, double width, const Color& color,
                                    bool bold = false);
  void heading(cmark_node* n);
  void paragraph(cmark_node* n, double indent);
  bool image_row(cmark_node* para);
  void table(cmark_node* n);
  void callout(cmark_node* n);
  void list(cmark_node* n, double indent);

  PdfDocument& doc_;
  const std::map<std::string, FigureImage>& figs_;
  LayoutStyle st_;  // body_size already scaled
  const std::string& name_;
  double y_ = 0;
  bool first_on_page_ = true;
};

std::vector<Line> Layout::paragraph_lines(cmark_node* para, double size, double width,
                                          const Color& color, bool bold) {
  std::vector<Piece> pieces;
  bool pending = false;
  InlineState st;
  st.bold = bold;
  collect_inline(para, st, color, pieces, pending);
  return wrap(doc_, std::move(pieces), size, width);
}

void Layout::draw_lines(const std::vector<Line>& lines, double x, double size, double width,
                        char align) {
  const double lh = size * st_.leading;
  for (const Line& l : lines) {
    ensure(lh);
    double dx = 0;
    if (align == 'r') dx = width - l.width;
    if (align == 'c') dx = 0.5 * (width - l.width);
    const double base = y_ + size * 0.95;
    for (size_t i = 0; i < l.pieces.size(); ++i) {
      doc_.text(doc_.page(), x + dx + l.xs[i], base, l.pieces[i].face, size, l.pieces[i].text,
                l.pieces[i].color);
    }
    y_ += lh;
    first_on_page_ = false;
  }
}

void Layout::heading(cmark_node* n) {
  const int level = cmark_node_get_heading_level(n);
  const double size = (level == 1 ? 15.5 : level == 2 ? 11.0 : 9.6) * st_.scale;
  const double before = level == 1 ? 0 : level == 2 ? 9 : 6;
  space(before);
  const auto lines =
      paragraph_lines(n, size, content_width(), level == 1 ? st_.ink : st_.accent, true);
  ensure(lines.size() * size * st_.leading + 14);
  // Sections and their titles are the PDF's bookmarks (level 3 headings are too small a part).
  if (level <= 2) {
    std::string title;
    for (const Line& l : lines) {
      for (const Piece& p : l.pieces) title += (title.empty() ? "" : " ") + p.text;
    }
    doc_.add_outline(title, level, doc_.page(), y_);
  }
  draw_lines(lines, left(), size, content_width());
  if (level == 1) {
    y_ += 2;
    doc_.fill_rect(doc_.page(), left(), y_, content_width(), 1.6, st_.accent);
    y_ += 7;
  } else {
    y_ += 2;
  }
}

bool Layout::image_row(cmark_node* para) {
  std::vector<std::pair<std::string, std::string>> images;  // name, caption
  size_t columns_hint = 0;
  for (cmark_node* c = cmark_node_first_child(para); c; c = cmark_node_next(c)) {
    const cmark_node_type t = cmark_node_get_type(c);
    if (t == CMARK_NODE_IMAGE) {
      const char* title = cmark_node_get_title(c);
      if (title && std::strncmp(title, "columns=", 8) == 0) {
        columns_hint = std::max<size_t>(columns_hint, std::strtoul(title + 8, nullptr, 10));
      }
      std::string url = cmark_node_get_url(c);
      if (url.rfind("figure:", 0) != 0) {
        throw InputError(name_, cmark_node_get_start_line(c), "",
                         "images must name a figure as figure:NAME, got '" + url + "'");
      }
      std::string caption;
      for (cmark_node* k = cmark_node_first_child(c); k; k = cmark_node_next(k)) {
        if (cmark_node_get_literal(k)) caption += cmark_node_get_literal(k);
      }
      images.emplace_back(url.substr(7), caption);
    } else if (t == CMARK_NODE_SOFTBREAK || t == CMARK_NODE_LINEBREAK ||
               (t == CMARK_NODE_TEXT && std::strspn(cmark_node_get_literal(c), " \t") ==
                                            std::strlen(cmark_node_get_literal(c)))) {
      continue;
    } else {
      return false;
    }
  }
  if (images.empty()) return false;
  const double gap = 12;
  const double full_width = content_width() * std::max(st_.scale, st_.min_figure_scale);
  // Each figure takes a share of the row by its width weight (1 unless the report says, e.g.
  // a smaller globe). A row laid out on more columns than it has images (an image titled
  // "columns=N") counts the missing columns as weight 1 each and is centred.
  double weights = 0;
  for (const auto& [name, caption] : images) {
    auto it = figs_.find(name);
    weights += it == figs_.end() ? 1.0 : it->second.width_weight;
  }
  const size_t columns = std::max(images.size(), columns_hint);
  const double unit_w =
      (full_width - gap * (columns - 1)) / (weights + static_cast<double>(columns - images.size()));
  const double row_width = unit_w * weights + gap * (images.size() - 1);
  double h = 0;
  for (const auto& [name, caption] : images) {
    auto it = figs_.find(name);
    if (it == figs_.end()) {
      throw InputError(
          name_, cmark_node_get_start_line(para),
          "", "unknown figure '" + name + "' (this report provides: " + [&] {
            std::string s;
            for (const auto& [k, v] : figs_) s += (s.empty() ? "" : ", ") + k;
            return s;
          }() + ")");
    }
    h = std::max(h, unit_w * it->second.width_weight * it->second.aspect);
  }
  const double caption_size = 7.8 * st_.scale;
  // Each caption wrapped to its figure's width first: the row is as tall as its tallest figure
  // with its caption (a long caption under a narrow figure takes three lines or more, and the
  // text after the row went over its last ones). At least the room of two caption lines under
  // the tallest figure, as rows always had.
  std::vector<std::vector<Line>> caption_lines;
  double row_height = h + caption_size * 3.6;
  for (const auto& image : images) {
    // Not a structured binding: clang 14 (the sanitizer and fuzz builds) refuses to capture
    // one in the caption's lambda below (allowed from C++20, implemented in clang 16).
    const auto& name = image.first;
    const auto& caption = image.second;
    const FigureImage& f = figs_.at(name);
    const double w = unit_w * f.width_weight;
    caption_lines.push_back(caption.empty() ? std::vector<Line>{}
                                            : wrap(
                                                  doc_,
                                                  [&] {
                                                    std::vector<Piece> p;
                                                    bool pend = false;
                                                    add_words(p, caption, FontFace::sans_oblique,
                                                              st_.muted, pend);
                                                    return p;
                                                  }(),
                                                  caption_size, w));
    const size_t n = caption_lines.back().size();
    if (n > 0) {
      // first baseline 1.35 sizes under the figure, 1.25 a line, a size under the last
      row_height =
          std::max(row_height, w * f.aspect + caption_size * (1.35 + 1.25 * (n - 1) + 1.0));
    }
  }
  space(4);
  ensure(row_height - caption_size);  // the last caption line on this page
  double x = left() + 0.5 * (content_width() - row_width);
  for (size_t k = 0; k < images.size(); ++k) {
    const FigureImage& f = figs_.at(images[k].first);
    const double w = unit_w * f.width_weight;
    const double ih = w * f.aspect;
    if (!f.jpeg.empty()) {
      doc_.image_jpeg(doc_.page(), f.jpeg, x, y_, w, ih);
    } else if (!f.pixels.pixels.empty()) {
      doc_.image(doc_.page(), f.pixels, x, y_, w, ih);  // tops aligned
    } else {
      doc_.image(doc_.page(), f.png, x, y_, w, ih);
    }
    double cy = y_ + ih + caption_size * 1.35;
    for (const Line& l : caption_lines[k]) {
      for (size_t i = 0; i < l.pieces.size(); ++i) {
        doc_.text(doc_.page(), x + 0.5 * (w - l.width) + l.xs[i], cy, l.pieces[i].face,
                  caption_size, l.pieces[i].text, l.pieces[i].color);
      }
      cy += caption_size * 1.25;
    }
    x += w + gap;
  }
  // A row without captions (a sparkline) needs no room for them.
  bool captions = false;
  for (const auto& image : images) captions |= !image.second.empty();
  y_ += captions ? row_height : h + caption_size * 1.2;
  first_on_page_ = false;
  return true;
}

void Layout::paragraph(cmark_node* n, double indent) {
  if (image_row(n)) return;
  // A paragraph that is all emphasis (*...*) is small print: notes and method descriptions.
  cmark_node* only = cmark_node_first_child(n);
  const bool small =
      only && cmark_node_next(only) == nullptr && cmark_node_get_type(only) == CMARK_NODE_EMPH;
  const double size = small ? st_.body_size * 0.84 : st_.body_size;
  const auto lines =
      paragraph_lines(n, size, content_width() - indent, small ? st_.muted : st_.ink);
  draw_lines(lines, left() + indent, size, content_width() - indent);
  y_ += size * 0.45;
}

void Layout::table(cmark_node* n) {
  const int ncols = cmark_gfm_extensions_get_table_columns(n);
  const uint8_t* align = cmark_gfm_extensions_get_table_alignments(n);
  const double size = st_.body_size - 0.4, pad = 3.0, lh = size * 1.22;
  // Cells as inline pieces.
  struct Row {
    bool header;
    std::vector<std::vector<Piece>> cells;
    // A cell that is one image of a figure (![](figure:NAME)) shows the figure one text line
    // high (the nightly summary's sparklines); "" for a text cell.
    std::vector<std::string> figures;
  };
  // The figure a cell is made of, or "" (text, or anything beside the image).
  auto cell_figure = [&](cmark_node* cell) -> std::string {
    cmark_node* only = cmark_node_first_child(cell);
    if (!only || cmark_node_next(only) || cmark_node_get_type(only) != CMARK_NODE_IMAGE) return "";
    const std::string url = cmark_node_get_url(only);
    if (url.rfind("figure:", 0) != 0) {
      throw InputError(name_, cmark_node_get_start_line(cell), "",
                       "images must name a figure as figure:NAME, got '" + url + "'");
    }
    const std::string name = url.substr(7);
    if (!figs_.count(name)) {
      throw InputError(name_, cmark_node_get_start_line(cell), "",
                       "unknown figure '" + name + "' in a table cell");
    }
    return name;
  };
  std::vector<Row> rows;
  for (cmark_node* r = cmark_node_first_child(n); r; r = cmark_node_next(r)) {
    Row row{cmark_gfm_extensions_get_table_row_is_header(r) != 0, {}, {}};
    for (cmark_node* c = cmark_node_first_child(r); c; c = cmark_node_next(c)) {
      std::vector<Piece> pieces;
      bool pend = false;
      InlineState st;
      st.bold = row.header;
      row.figures.push_back(cell_figure(c));
      if (row.figures.back().empty()) {
        collect_inline(c, st, row.header ? st_.ink : st_.ink, pieces, pend);
      }
      row.cells.push_back(std::move(pieces));
    }
    row.cells.resize(ncols);
    row.figures.resize(ncols);
    rows.push_back(std::move(row));
  }
  // A cell figure's size on the page: one line high, as wide as its aspect makes it [pt].
  auto figure_width = [&](const std::string& name) { return lh / figs_.at(name).aspect; };
  // Natural column widths (one line), shrunk proportionally when too wide.
  std::vector<double> natural(ncols, 0);
  for (const Row& row : rows) {
    for (int c = 0; c < ncols; ++c) {
      const double w = row.figures[c].empty() ? wrap(doc_, row.cells[c], size, 1e9).front().width
                                              : figure_width(row.figures[c]);
      natural[c] = std::max(natural[c], w + 2 * pad);
    }
  }
  double total = 0;
  for (double w : natural) total += w;
  std::vector<double> widths = natural;
  const double avail = content_width();
  if (total > avail) {
    // Shrink only columns wider than an equal share.
    const double share = avail / ncols;
    double fixed = 0, flexible = 0;
    for (double w : natural) (w <= share ? fixed : flexible) += w;
    for (double& w : widths) {
      if (w > share) w = w / flexible * (avail - fixed);
    }
    // No column narrower than its widest word (or figure): a word cannot wrap, and below that
    // width it would run into the next column. The width comes from the columns with room.
    std::vector<double> least(ncols, 0);
    for (const Row& row : rows) {
      for (int c = 0; c < ncols; ++c) {
        double w = row.figures[c].empty() ? 0 : figure_width(row.figures[c]);
        double glued = 0;  // pieces without a blank between them wrap as one
        for (const Piece& p : row.cells[c]) {
          if (p.hard_break) {
            glued = 0;
            continue;
          }
          const double pw = doc_.text_width(p.face, size, p.text);
          glued = p.space_before ? pw : glued + pw;
          w = std::max(w, glued);
        }
        least[c] = std::max(least[c], w + 2 * pad);
      }
    }
    double deficit = 0, room = 0;
    for (int c = 0; c < ncols; ++c) {
      if (widths[c] < least[c]) {
        deficit += least[c] - widths[c];
        widths[c] = least[c];
      } else {
        room += widths[c] - least[c];
      }
    }
    if (deficit > 0 && room > 0) {
      const double take = std::min(1.0, deficit / room);
      for (int c = 0; c < ncols; ++c) {
        if (widths[c] > least[c]) widths[c] -= take * (widths[c] - least[c]);
      }
    }
  } else {
    // Spread the spare width over the last column so tables span the page.
    widths.back() += avail - total;
  }
  space(3);
  for (size_t ri = 0; ri < rows.size(); ++ri) {
    const Row& row = rows[ri];
    std::vector<std::vector<Line>> cell_lines(ncols);
    size_t nlines = 1;
    for (int c = 0; c < ncols; ++c) {
      cell_lines[c] = wrap(doc_, row.cells[c], size, widths[c] - 2 * pad);
      nlines = std::max(nlines, cell_lines[c].size());
    }
    const double h = nlines * lh + 2 * pad - 2;
    ensure(h);
    if (row.header) {
      doc_.fill_rect(doc_.page(), left(), y_, avail, h, Color{0.90, 0.92, 0.95, 1});
    } else if (ri % 2 == 0) {
      doc_.fill_rect(doc_.page(), left(), y_, avail, h, Color{0.965, 0.97, 0.98, 1});
    }
    double x = left();
    for (int c = 0; c < ncols; ++c) {
      const char a = align && align[c] ? static_cast<char>(align[c]) : 'l';
      if (!row.figures[c].empty()) {
        const FigureImage& f = figs_.at(row.figures[c]);
        const double fw = std::min(figure_width(row.figures[c]), widths[c] - 2 * pad);
        const double fh = fw * f.aspect;
        const double fx = a == 'r'   ? x + widths[c] - pad - fw
                          : a == 'c' ? x + 0.5 * (widths[c] - fw)
                                     : x + pad;
        const double fy = y_ + 0.5 * (h - fh);
        if (!f.pixels.pixels.empty()) {
          doc_.image(doc_.page(), f.pixels, fx, fy, fw, fh);
        } else {
          doc_.image(doc_.page(), f.png, fx, fy, fw, fh);
        }
        x += widths[c];
        continue;
      }
      double ly = y_ + pad - 1;
      for (const Line& l : cell_lines[c]) {
        double dx = pad;
        if (a == 'r') dx = widths[c] - pad - l.width;
        if (a == 'c') dx = 0.5 * (widths[c] - l.width);
        for (size_t i = 0; i < l.pieces.size(); ++i) {
          doc_.text(doc_.page(), x + dx + l.xs[i], ly + size * 0.95, l.pieces[i].face, size,
                    l.pieces[i].text, l.pieces[i].color);
        }
        ly += lh;
      }
      x += widths[c];
    }
    y_ += h;
    first_on_page_ = false;
    if (row.header) doc_.line(doc_.page(), left(), y_, left() + avail, y_, st_.accent, 0.6);
  }
  doc_.line(doc_.page(), left(), y_, left() + avail, y_, st_.rule, 0.5);
  y_ += st_.body_size * 0.8;
}

void Layout::callout(cmark_node* n) {
  // The first paragraph starts with "[!KIND]".
  cmark_node* first = cmark_node_first_child(n);
  std::string kind;
  if (first && cmark_node_get_type(first) == CMARK_NODE_PARAGRAPH) {
    cmark_node* t = cmark_node_first_child(first);
    if (t && cmark_node_get_type(t) == CMARK_NODE_TEXT) {
      const std::string lit = cmark_node_get_literal(t);
      if (lit.rfind("[!", 0) == 0) {
        const size_t close = lit.find(']');
        if (close != std::string::npos) {
          kind = lit.substr(2, close - 2);
          std::string rest = lit.substr(close + 1);
          cmark_node_set_literal(t, rest.c_str());
          // The line break after the marker is not content.
          cmark_node* next = cmark_node_next(t);
          if (rest.empty() && next &&
              (cmark_node_get_type(next) == CMARK_NODE_SOFTBREAK ||
               cmark_node_get_type(next) == CMARK_NODE_LINEBREAK)) {
            cmark_node_free(next);
          }
        }
      }
    }
  }
  for (char& c : kind) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  Color bar{0.45, 0.50, 0.58, 1}, fill{0.95, 0.96, 0.97, 1};
  if (kind == "GREEN") {
    bar = {0.10, 0.53, 0.27, 1};
    fill = {0.90, 0.96, 0.91, 1};
  } else if (kind == "YELLOW") {
    bar = {0.80, 0.56, 0.0, 1};
    fill = {1.0, 0.96, 0.84, 1};
  } else if (kind == "RED") {
    bar = {0.76, 0.11, 0.13, 1};
    fill = {0.99, 0.91, 0.91, 1};
  }
  const double pad = 7, barw = 5;
  const double w = content_width() - 2 * pad - barw;
  std::vector<std::vector<Line>> paras;
  double h = 0;
  const double lh = (st_.body_size + 0.6) * st_.leading;
  for (cmark_node* p = first; p; p = cmark_node_next(p)) {
    if (cmark_node_get_type(p) != CMARK_NODE_PARAGRAPH) continue;
    paras.push_back(paragraph_lines(p, st_.body_size + 0.6, w, st_.ink));
    h += paras.back().size() * lh + 3;
  }
  h += 2 * pad - 3;
  space(2);
  ensure(h);
  doc_.fill_rect(doc_.page(), left(), y_, content_width(), h, fill);
  doc_.fill_rect(doc_.page(), left(), y_, barw, h, bar);
  const double y0 = y_;
  y_ += pad;
  for (const auto& lines : paras) {
    draw_lines(lines, left() + barw + pad, st_.body_size + 0.6, w);
    y_ += 3;
  }
  y_ = y0 + h + st_.body_size * 0.7;
  first_on_page_ = false;
}

void Layout::list(cmark_node* n, double indent) {
  const bool ordered = cmark_node_get_list_type(n) == CMARK_ORDERED_LIST;
  int number = cmark_node_get_list_start(n);
  for (cmark_node* item = cmark_node_first_child(n); item; item = cmark_node_next(item)) {
    const std::string bullet = ordered ? std::to_string(number++) + "." : "\xE2\x80\xA2";
    const double hang = 11;
    bool first = true;
    for (cmark_node* b = cmark_node_first_child(item); b; b = cmark_node_next(b)) {
      if (cmark_node_get_type(b) == CMARK_NODE_PARAGRAPH) {
        const auto lines =
            paragraph_lines(b, st_.body_size, content_width() - indent - hang, st_.ink);
        ensure(st_.body_size * st_.leading);
        if (first) {
          doc_.text(doc_.page(), left() + indent + 2, y_ + st_.body_size * 0.95, FontFace::sans,
                    st_.body_size, bullet, st_.muted);
        }
        draw_lines(lines, left() + indent + hang, st_.body_size, content_width() - indent - hang);
        y_ += 1.5;
      } else {
        block(b, indent + hang);
      }
      first = false;
    }
  }
  y_ += st_.body_size * 0.4;
}

void Layout::block(cmark_node* n, double indent) {
  switch (cmark_node_get_type(n)) {
    case CMARK_NODE_HEADING:
      heading(n);
      break;
    case CMARK_NODE_PARAGRAPH:
      paragraph(n, indent);
      break;
    case CMARK_NODE_BLOCK_QUOTE:
      callout(n);
      break;
    case CMARK_NODE_LIST:
      list(n, indent);
      break;
    case CMARK_NODE_HTML_BLOCK:
      // <!-- page --> starts a new page (a briefing's second page); other HTML is not PDF.
      if (std::strstr(cmark_node_get_literal(n), "<!-- page -->") && !first_on_page_) new_page();
      break;
    case CMARK_NODE_THEMATIC_BREAK:
      space(3);
      doc_.line(doc_.page(), left(), y_, left() + content_width(), y_, st_.rule, 0.6);
      y_ += 6;
      break;
    case CMARK_NODE_CODE_BLOCK: {
      std::vector<Piece> pieces;
      bool pend = false;
      std::string text = cmark_node_get_literal(n);
      size_t start = 0;
      while (start < text.size()) {
        const size_t end = text.find('\n', start);
        add_words(pieces, text.substr(start, end - start), FontFace::mono, st_.ink, pend);
        Piece br;
        br.hard_break = true;
        pieces.push_back(br);
        if (end == std::string::npos) break;
        start = end + 1;
      }
      draw_lines(wrap(doc_, pieces, st_.body_size - 1, content_width() - indent), left() + indent,
                 st_.body_size - 1, content_width() - indent);
      y_ += 4;
      break;
    }
    default:
      if (std::strcmp(cmark_node_get_type_string(n), "table") == 0) table(n);
      break;  // raw HTML and the like are not part of a PDF
  }
}

void Layout::finish() {
  const int pages = doc_.page_count();
  for (int i = 0; i < pages; ++i) {
    HPDF_Page p = doc_.page_at(i);
    const double y = doc_.page_height() - st_.margin_bottom + 20;
    doc_.line(p, left(), y - 10, left() + content_width(), y - 10, st_.rule, 0.5);
    const std::string num = "page " + std::to_string(i + 1) + " of " + std::to_string(pages);
    // The footer names the input file, which must stay whole: when it does not fit beside the
    // page number it is set smaller (down to 6 pt), then wrapped at blanks onto a second line
    // below the first (the bottom margin has the room).
    const double room = content_width() - doc_.text_width(FontFace::sans, 7.2, num) - 12;
    double size = 7.2;
    while (size > 6.0 && doc_.text_width(FontFace::sans, size, st_.footer) > room) size -= 0.2;
    std::vector<std::string> footer_lines = {st_.footer};
    if (doc_.text_width(FontFace::sans, size, st_.footer) > room) {
      std::vector<Piece> words;
      bool pend = false;
      add_words(words, st_.footer, FontFace::sans, st_.muted, pend);
      footer_lines.clear();
      for (const Line& l : wrap(doc_, words, size, room)) {
        std::string text;
        for (const Piece& w : l.pieces) text += (text.empty() ? "" : " ") + w.text;
        footer_lines.push_back(text);
      }
    }
    for (size_t k = 0; k < footer_lines.size(); ++k) {
      doc_.text(p, left(), y + k * size * 1.2, FontFace::sans, size, footer_lines[k], st_.muted);
    }
    doc_.text(p, left() + content_width() - doc_.text_width(FontFace::sans, 7.2, num), y,
              FontFace::sans, 7.2, num, st_.muted);
  }
}

struct ParserDeleter {
  void operator()(cmark_parser* p) const { cmark_parser_free(p); }
};
struct NodeDeleter {
  void operator()(cmark_node* n) const { cmark_node_free(n); }
};

}  // namespace

void layout_markdown(PdfDocument& doc, const std::string& markdown,
                     const std::map<std::string, FigureImage>& figures, const LayoutStyle& style,
                     const std::string& template_name) {
  // cmark-gfm 0.29 registers its extensions behind a plain `static int registered` flag: two
  // threads laying out their first page at once (the nightly's workers) could both register
  // them, and the second registration gives the table node type a new number, so a table
  // parsed in between by the first thread reads as "<unknown>" and vanished from its briefing
  // (found by the nightly kill test: one briefing of 500 without any of its tables).
  static std::once_flag registered;
  std::call_once(registered, [] { cmark_gfm_core_extensions_ensure_registered(); });
  std::unique_ptr<cmark_parser, ParserDeleter> parser(cmark_parser_new(CMARK_OPT_DEFAULT));
  if (cmark_syntax_extension* table = cmark_find_syntax_extension("table")) {
    cmark_parser_attach_syntax_extension(parser.get(), table);
  }
  cmark_parser_feed(parser.get(), markdown.data(), markdown.size());
  std::unique_ptr<cmark_node, NodeDeleter> root(cmark_parser_finish(parser.get()));
  Layout layout(doc, figures, style, template_name);
  for (cmark_node* n = cmark_node_first_child(root.get()); n; n = cmark_node_next(n)) {
    layout.block(n);
  }
  layout.finish();
}

}  // namespace apsis::report
