// compute/uq/model.h: what the UQ methods need to know of a model: its named inputs and outputs
// and a function that evaluates one point. The MAV ascent model is one such model; the test
// functions (Ishigami, Sobol G, linear) are others.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace apsis::compute {

// One named quantity of a model [unit as stated in `unit`].
struct UqVariable {
  std::string name;         // machine name, as in CSV headers and JSON keys: "att_roll"
  std::string unit;         // unit of the values the model takes or gives: "deg", "km", "" [-]
  std::string description;  // one line for tables: "initial attitude knowledge error, roll"
};

// A model: evaluate(x, y) reads inputs.size() values from x (in the inputs' units), writes
// outputs.size() values to y (in the outputs' units) and returns a status flag: 0 = nominal,
// anything else = a failure the model reports (the outputs are still finite, so that a
// pick-freeze layout never breaks; failed runs are counted and reported, never dropped).
// evaluate must be safe to call from several threads at once.
struct UqModel {
  std::string name;
  std::vector<UqVariable> inputs;
  std::vector<UqVariable> outputs;
  std::function<int(const double* x, double* y)> evaluate;
};

}  // namespace apsis::compute
