// report/report.h: the rooms of the report layer (apsis_report: Cairo/Pango plots, libharu
// PDF, Markdown + Mustache templates, golden images).
#pragma once
#include "report/brief/brief.h"                  // the per-event decision briefing
#include "report/image/golden.h"                 // golden-image comparison
#include "report/pdf/pdf_document.h"             // libharu document, fonts, images
#include "report/plot/axes.h"                    // axes, ticks, legends
#include "report/plot/encounter_plane_plot.h"    // the encounter-plane plot
#include "report/plot/figure.h"                  // Cairo canvas with Pango text
#include "report/plot/ticks.h"                   // nice ticks, number formatting
#include "report/template/markdown_layout.h"     // Markdown to PDF pages
#include "report/template/mustache_fill.h"       // Mustache fields from JSON
#include "report/text/fonts.h"                   // DejaVu fonts via fontconfig
