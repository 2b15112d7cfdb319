#ifndef PROXIMA_MODELS_BATTERY_H_
#define PROXIMA_MODELS_BATTERY_H_

#include <string>
#include <vector>

namespace proxima {

/// Electrical power drawn by the rotors and the avionics (docs/design.md): each
/// rotor draws coefficient * T^exponent [W], T its free-air thrust k_f w^2 [N].
struct PowerModelParameters {
  double coefficient = 5.73;  ///< [W / N^exponent]
  double exponent = 1.6;      ///< [-]
  double avionics = 6.0;      ///< constant draw [W]

  bool IsValid(std::string* error) const;
  /// Electrical power of one rotor producing free-air thrust `thrust` [W].
  double RotorPower(double thrust) const;
};

/// A lithium pack: open-circuit voltage per cell from a state-of-charge
/// table, a series resistance, and coulomb counting.
struct BatteryParameters {
  int cells = 4;
  std::vector<double> soc_table{0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0};
  std::vector<double> cell_ocv_table{3.5, 3.55, 3.65, 3.75, 3.9, 4.1, 4.2};  ///< [V]
  double internal_resistance = 0.05;                                         ///< pack [Ohm]
  double capacity = 5.0;                                                     ///< [Ah]
  double initial_soc = 1.0;                                                  ///< [0, 1]

  bool IsValid(std::string* error) const;
};

/// Terminal voltage and current for a power demand.
struct BatteryReading {
  double voltage = 0.0;     ///< terminal voltage [V]
  double current = 0.0;     ///< [A]
  double soc = 0.0;         ///< state of charge after the draw [0, 1]
  bool overloaded = false;  ///< the demand exceeded what the pack can give
};

class Battery {
 public:
  /// Throws std::invalid_argument if the parameters are invalid.
  explicit Battery(BatteryParameters parameters = {});

  /// Open-circuit pack voltage at the current state of charge [V].
  double OpenCircuitVoltage() const;

  /// Draws `power` [W] for `dt` [s]: solves V I = P with V = OCV - R I, and
  /// counts the charge. A demand above OCV^2 / (4 R) is capped and flagged.
  BatteryReading Draw(double power, double dt);

  double soc() const { return soc_; }

 private:
  BatteryParameters parameters_;
  double soc_;
};

}  // namespace proxima

#endif  // PROXIMA_MODELS_BATTERY_H_
