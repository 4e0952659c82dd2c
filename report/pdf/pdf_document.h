// report/pdf/pdf_document.h: a PDF document on libharu: A4 pages, embedded DejaVu fonts (UTF-8),
// PNG images, text measured for layout, deterministic bytes (no date but the one given).
#pragma once
#include <hpdf.h>

#include <cstdint>
#include <string>
#include <vector>

#include "render/image/rgb_image.h"
#include "report/plot/figure.h"
#include "report/text/fonts.h"

namespace apsis::report {

struct PdfInfo {
  std::string title, author, subject, creator = "apsis";
  int64_t creation_unix_seconds = 0;  // the document's date (from the input, never "now")
};

class PdfDocument {
 public:
  PdfDocument();
  ~PdfDocument();
  PdfDocument(const PdfDocument&) = delete;
  PdfDocument& operator=(const PdfDocument&) = delete;

  void set_info(const PdfInfo& info);
  // A new A4 portrait page (595.28 x 841.89 pt); becomes the current page.
  HPDF_Page add_page();
  HPDF_Page page() const { return page_; }
  int page_count() const { return static_cast<int>(pages_.size()); }
  HPDF_Page page_at(int i) const { return pages_.at(i); }
  double page_width() const;
  double page_height() const;

  HPDF_Font font(FontFace face);
  double text_width(FontFace face, double size, const std::string& utf8);

  // Drawing in top-left coordinates (y down, points), converted to PDF's bottom-left here.
  void text(HPDF_Page p, double x, double y_baseline, FontFace face, double size,
            const std::string& utf8, const Color& color);
  void fill_rect(HPDF_Page p, double x, double y, double w, double h, const Color& c);
  void stroke_rect(HPDF_Page p, double x, double y, double w, double h, const Color& c,
                   double width);
  void line(HPDF_Page p, double x0, double y0, double x1, double y1, const Color& c, double width);
  // A PNG (bytes) scaled into the box.
  void image(HPDF_Page p, const std::string& png, double x, double y, double w, double h);
  // The same from raw RGB pixels (compressed by the document's deflate, no PNG round trip).
  void image(HPDF_Page p, const render::RgbImage& rgb, double x, double y, double w, double h);
  // The same from JPEG bytes (embedded as DCT data, not recompressed).
  void image_jpeg(HPDF_Page p, const std::string& jpeg, double x, double y, double w, double h);

  // A bookmark in the document's outline pointing at `y` [pt from the page's top] of `p`: level
  // 1 at the top of the outline, deeper levels under the latest level 1 (at the top when there
  // is none). The viewer opens with the outline shown.
  void add_outline(const std::string& utf8_title, int level, HPDF_Page p, double y);

  // The document as bytes; throws std::runtime_error on a libharu error.
  std::string bytes();

 private:
  // Draws a loaded image with its top left at (x, y) from the page's top left [pt].
  void place(HPDF_Page p, HPDF_Image img, double x, double y, double w, double h);
  void check(const char* what);
  HPDF_Doc doc_ = nullptr;
  HPDF_Page page_ = nullptr;
  std::vector<HPDF_Page> pages_;
  HPDF_Font fonts_[4] = {nullptr, nullptr, nullptr, nullptr};
  HPDF_Outline outline_top_ = nullptr;  // the latest level-1 bookmark
  unsigned long error_ = 0, detail_ = 0;
  friend void pdf_error_handler(HPDF_STATUS, HPDF_STATUS, void*);
};

}  // namespace apsis::report
