// compute/pc/pc_methods.h: the factories of the methods (one file a method in compute/pc/).
// pc_methods() in pc_method.h lists them; a factory that returns nullptr is left out.
#pragma once
#include <memory>

#include "compute/pc/pc_method.h"

namespace apsis::compute {

std::unique_ptr<PcMethod> make_foster_method();           // pc/foster.h
std::unique_ptr<PcMethod> make_elrod_method();            // pc/elrod.h
std::unique_ptr<PcMethod> make_alfano2005_method();       // pc/alfano2005.h
std::unique_ptr<PcMethod> make_chan1997_method();         // pc/chan1997.h
std::unique_ptr<PcMethod> make_patera2005_method();       // pc/patera2005.h
std::unique_ptr<PcMethod> make_laas2015_method();         // pc/laas2015.h
std::unique_ptr<PcMethod> make_alfriend1999_method();     // pc/alfriend1999.h
std::unique_ptr<PcMethod> make_alfriend1999max_method();  // pc/alfriend1999.h
std::unique_ptr<PcMethod> make_square_method();           // pc/square.h
std::unique_ptr<PcMethod> make_hall3d_method();           // pc/hall3d.h
std::unique_ptr<PcMethod> make_mc_method();               // pc/monte_carlo.h
std::unique_ptr<PcMethod> make_mc_twobody_method();       // pc/monte_carlo.h
std::unique_ptr<PcMethod> make_mc_importance_method();    // pc/monte_carlo.h
std::unique_ptr<PcMethod> make_plausibility_method();     // pc/plausibility.h

}  // namespace apsis::compute
