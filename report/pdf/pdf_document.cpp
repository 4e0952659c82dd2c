#include "report/pdf/pdf_document.h"

#include <cstdio>
#include <ctime>
#include <stdexcept>

namespace apsis::report {

// libharu reports errors through a C callback; throwing through C frames is not safe, so the
// error is recorded and checked after each call that matters.
void pdf_error_handler(HPDF_STATUS error, HPDF_STATUS detail, void* user) {
  auto* doc = static_cast<PdfDocument*>(user);
  if (doc->error_ == 0) {
    doc->error_ = error;
    doc->detail_ = detail;
  }
}

PdfDocument::PdfDocument() {
  doc_ = HPDF_New(pdf_error_handler, this);
  if (!doc_) throw std::runtime_error("libharu: cannot create a document");
  HPDF_SetCompressionMode(doc_, HPDF_COMP_ALL);
  HPDF_UseUTFEncodings(doc_);
  HPDF_SetCurrentEncoder(doc_, "UTF-8");
  check("set up");
}

PdfDocument::~PdfDocument() { HPDF_Free(doc_); }

void PdfDocument::check(const char* what) {
  if (error_ != 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "libharu error 0x%04lX (detail %lu) in %s", error_, detail_,
                  what);
    throw std::runtime_error(buf);
  }
}

void PdfDocument::set_info(const PdfInfo& info) {
  HPDF_SetInfoAttr(doc_, HPDF_INFO_TITLE, info.title.c_str());
  HPDF_SetInfoAttr(doc_, HPDF_INFO_AUTHOR, info.author.c_str());
  HPDF_SetInfoAttr(doc_, HPDF_INFO_SUBJECT, info.subject.c_str());
  HPDF_SetInfoAttr(doc_, HPDF_INFO_CREATOR, info.creator.c_str());
  const std::time_t t = static_cast<std::time_t>(info.creation_unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  HPDF_Date d{tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min,
              tm.tm_sec,         'Z',           0,          0};
  HPDF_SetInfoDateAttr(doc_, HPDF_INFO_CREATION_DATE, d);
  check("document information");
}

HPDF_Page PdfDocument::add_page() {
  page_ = HPDF_AddPage(doc_);
  HPDF_Page_SetSize(page_, HPDF_PAGE_SIZE_A4, HPDF_PAGE_PORTRAIT);
  pages_.push_back(page_);
  check("add page");
  return page_;
}

void PdfDocument::add_outline(const std::string& title, int level, HPDF_Page p, double y) {
  HPDF_Outline parent = level >= 2 ? outline_top_ : nullptr;
  HPDF_Outline o = HPDF_CreateOutline(doc_, parent, title.c_str(), HPDF_GetEncoder(doc_, "UTF-8"));
  HPDF_Destination dst = HPDF_Page_CreateDestination(p);
  // Fit the page width with the heading at the top (libharu refuses an XYZ zoom of 0).
  HPDF_Destination_SetFitH(dst, HPDF_Page_GetHeight(p) - y);
  HPDF_Outline_SetDestination(o, dst);
  HPDF_Outline_SetOpened(o, HPDF_TRUE);
  if (level <= 1) outline_top_ = o;
  HPDF_SetPageMode(doc_, HPDF_PAGE_MODE_USE_OUTLINE);
  check("outline");
}

double PdfDocument::page_width() const { return HPDF_Page_GetWidth(page_); }
double PdfDocument::page_height() const { return HPDF_Page_GetHeight(page_); }

HPDF_Font PdfDocument::font(FontFace face) {
  const int i = static_cast<int>(face);
  if (!fonts_[i]) {
    const std::string path = font_file(face);
    const char* name = HPDF_LoadTTFontFromFile(doc_, path.c_str(), HPDF_TRUE);
    check(("loading font " + path).c_str());
    fonts_[i] = HPDF_GetFont(doc_, name, "UTF-8");
    check("font");
  }
  return fonts_[i];
}

double PdfDocument::text_width(FontFace face, double size, const std::string& s) {
  const HPDF_TextWidth tw = HPDF_Font_TextWidth(
      font(face), reinterpret_cast<const HPDF_BYTE*>(s.data()), static_cast<HPDF_UINT>(s.size()));
  return tw.width * size / 1000.0;
}

void PdfDocument::text(HPDF_Page p, double x, double y, FontFace face, double size,
                       const std::string& s, const Color& c) {
  if (s.empty()) return;
  const double h = HPDF_Page_GetHeight(p);
  HPDF_Page_SetRGBFill(p, c.r, c.g, c.b);
  HPDF_Page_BeginText(p);
  HPDF_Page_SetFontAndSize(p, font(face), size);
  HPDF_Page_TextOut(p, x, h - y, s.c_str());
  HPDF_Page_EndText(p);
}

void PdfDocument::fill_rect(HPDF_Page p, double x, double y, double w, double hh, const Color& c) {
  const double h = HPDF_Page_GetHeight(p);
  HPDF_Page_SetRGBFill(p, c.r, c.g, c.b);
  HPDF_Page_Rectangle(p, x, h - y - hh, w, hh);
  HPDF_Page_Fill(p);
}

void PdfDocument::stroke_rect(HPDF_Page p, double x, double y, double w, double hh, const Color& c,
                              double width) {
  const double h = HPDF_Page_GetHeight(p);
  HPDF_Page_SetRGBStroke(p, c.r, c.g, c.b);
  HPDF_Page_SetLineWidth(p, width);
  HPDF_Page_Rectangle(p, x, h - y - hh, w, hh);
  HPDF_Page_Stroke(p);
}

void PdfDocument::line(HPDF_Page p, double x0, double y0, double x1, double y1, const Color& c,
                       double width) {
  const double h = HPDF_Page_GetHeight(p);
  HPDF_Page_SetRGBStroke(p, c.r, c.g, c.b);
  HPDF_Page_SetLineWidth(p, width);
  HPDF_Page_MoveTo(p, x0, h - y0);
  HPDF_Page_LineTo(p, x1, h - y1);
  HPDF_Page_Stroke(p);
}

void PdfDocument::image(HPDF_Page p, const std::string& png, double x, double y, double w,
                        double hh) {
  HPDF_Image img = HPDF_LoadPngImageFromMem(doc_, reinterpret_cast<const HPDF_BYTE*>(png.data()),
                                            static_cast<HPDF_UINT>(png.size()));
  check("PNG image");
  place(p, img, x, y, w, hh);
}

void PdfDocument::place(HPDF_Page p, HPDF_Image img, double x, double y, double w, double hh) {
  const double h = HPDF_Page_GetHeight(p);  // libharu's origin is the bottom left
  HPDF_Page_DrawImage(p, img, x, h - y - hh, w, hh);
}

void PdfDocument::image(HPDF_Page p, const render::RgbImage& rgb, double x, double y, double w,
                        double hh) {
  HPDF_Image img =
      HPDF_LoadRawImageFromMem(doc_, rgb.pixels.data(), static_cast<HPDF_UINT>(rgb.width),
                               static_cast<HPDF_UINT>(rgb.height), HPDF_CS_DEVICE_RGB, 8);
  check("raw image");
  place(p, img, x, y, w, hh);
}

void PdfDocument::image_jpeg(HPDF_Page p, const std::string& jpeg, double x, double y, double w,
                             double hh) {
  HPDF_Image img = HPDF_LoadJpegImageFromMem(doc_, reinterpret_cast<const HPDF_BYTE*>(jpeg.data()),
                                             static_cast<HPDF_UINT>(jpeg.size()));
  check("JPEG image");
  place(p, img, x, y, w, hh);
}

std::string PdfDocument::bytes() {
  HPDF_SaveToStream(doc_);
  check("save");
  std::string out(HPDF_GetStreamSize(doc_), '\0');
  HPDF_ResetStream(doc_);
  HPDF_UINT32 n = static_cast<HPDF_UINT32>(out.size());
  HPDF_ReadFromStream(doc_, reinterpret_cast<HPDF_BYTE*>(out.data()), &n);
  out.resize(n);
  error_ = 0;  // reading to the end reports HPDF_STREAM_EOF, which is not an error
  return out;
}

}  // namespace apsis::report
