// report/report.h: the rooms of the report layer (apsis_report: Cairo/Pango plots, libharu
// PDF, Markdown + Mustache templates, golden images).
#pragma once
#include "report/brief/brief.h"                // the per-event decision briefing
#include "report/brief/json_read.h"            // reading numbers back from the results' JSON forms
#include "report/brief/manoeuvre_figures.h"    // the trade-space figure from its JSON
#include "report/brief/scaled_pc_figures.h"    // scaled-Pc and realism figures from results
#include "report/image/golden.h"               // golden-image comparison
#include "report/mav_report/mav_report.h"      // the MAV uncertainty study as a PDF report
#include "report/nightly/summary.h"            // the nightly summary: ranked events, sparklines
#include "report/pdf/pdf_document.h"           // libharu document, fonts, images
#include "report/plot/axes.h"                  // axes, ticks, legends
#include "report/plot/colormap.h"              // the colour map of every heat map
#include "report/plot/contour.h"               // iso-lines of a gridded field by marching squares
#include "report/plot/encounter_labels.h"      // the encounter view with legend and labels
#include "report/plot/encounter_plane_plot.h"  // the encounter-plane plot
#include "report/plot/figure.h"                // Cairo canvas with Pango text
#include "report/plot/heat_map.h"
#include "report/plot/legend.h"           // the legend plate of a 3-D view
#include "report/plot/manoeuvre_plots.h"  // the manoeuvre trade-space maps and curve
#include "report/plot/orbits_labels.h"  // the orbits view with title, legend, TCA label              // grids as viridis images, colour bars
#include "report/plot/scaled_pc_plots.h"  // the figures of scaled Pc and covariance realism
#include "report/plot/ticks.h"            // nice ticks, number formatting
#include "report/plot/uq_plots.h"         // the figures of a Monte Carlo uncertainty study
#include "report/plot/view_labels.h"      // labelling a GL view: canvas, title band, plates, notes
#include "report/template/markdown_layout.h"  // Markdown to PDF pages
#include "report/template/mustache_fill.h"    // Mustache fields from JSON
#include "report/template/report_pipeline.h"  // template lookup, document date, PDF fitting
#include "report/text/fonts.h"                // DejaVu fonts via fontconfig
