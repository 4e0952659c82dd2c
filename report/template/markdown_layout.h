// report/template/markdown_layout.h: lay out Markdown (CommonMark + GFM tables) on PDF pages.
// What a briefing template can use: # ## ### headings, paragraphs with **bold**, *italic* and
// `code`, GFM tables (with :--: alignment), bullet lists, --- rules, images of named figures
// (![caption](figure:NAME); a paragraph of images only becomes a row of figures side by side,
// and ![caption](figure:NAME "columns=2") lays a row out as if it had 2 columns, centred; a
// table cell that is one such image shows the figure one line high, e.g. a sparkline),
// small print (a paragraph that is all *emphasis*), page breaks (a line <!-- page -->),
// and call-out boxes: a block quote whose first line is [!GREEN], [!YELLOW], [!RED] or [!NOTE].
// Headings of levels 1 and 2 become the PDF's bookmarks.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "render/image/rgb_image.h"
#include "report/pdf/pdf_document.h"
#include "report/plot/figure.h"

namespace apsis::report {

struct FigureImage {
  std::string png;       // PNG bytes (rasterised at 2x or more for print)
  double aspect = 0.75;  // height / width
  // Raw pixels instead of PNG: embedded as they are (the PDF's own deflate is the only
  // compression), which saves a PNG encode and decode per figure (about half a briefing's
  // zlib time). Used when not empty.
  render::RgbImage pixels;
  // JPEG bytes (photographic views): embedded as they are, no recompression. Used first when
  // not empty.
  std::string jpeg;
  // Its share of an image row's width against the others' (1 each by default): the briefing's
  // globe is the smaller picture beside the encounter plots.
  double width_weight = 1.0;
};

// The figure's pixels, for the layout (no PNG round trip).
FigureImage figure_image(Figure& figure);

struct LayoutStyle {
  double margin_left = 42, margin_right = 42, margin_top = 40, margin_bottom = 46;  // [pt]
  double body_size = 9.2;                                                           // [pt]
  double leading = 1.32;  // line height / font size
  Color ink{0.11, 0.12, 0.15, 1};
  Color muted{0.38, 0.40, 0.45, 1};
  Color accent{0.16, 0.25, 0.42, 1};
  Color rule{0.80, 0.82, 0.86, 1};
  std::string footer;  // left footer text; the page number goes right
  // Multiplies text sizes and the width of figure rows (to fit a page), within floors: body
  // text never below min_body_size, figure rows never below min_figure_scale of the full
  // width (the figures' own text is drawn for about full width: 7.6 pt ticks in 250 pt).
  double scale = 1.0;
  double min_body_size = 9.0;      // [pt]
  double min_figure_scale = 0.93;  // [-]
};

// Lays `markdown` out into `doc` (adding pages as needed). Unknown figure names are an
// InputError naming `template_name`.
void layout_markdown(PdfDocument& doc, const std::string& markdown,
                     const std::map<std::string, FigureImage>& figures, const LayoutStyle& style,
                     const std::string& template_name);

}  // namespace apsis::report
