// report/brief/manoeuvre_figures.h: the trade-space figure from the JSON form of
// compute::TradeSpace (the Decision's mitigation part, or `apsis manoeuvre --json`), as the
// briefing's mitigation page and `apsis manoeuvre --png` draw it.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>

#include "report/plot/figure.h"

namespace apsis::report {

// trade: compute::to_json(TradeSpace); yellow, red: the verdict thresholds [-].
std::unique_ptr<Figure> manoeuvre_figure(const nlohmann::json& trade, double yellow, double red,
                                         double width_pt = 500, double scale = 4.0);

}  // namespace apsis::report
