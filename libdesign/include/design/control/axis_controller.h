#pragma once
// The feedback chain of one AMB control axis, thesis Fig. 4.2 with the elements of a real loop:
//
//   sensor y [m] → delay (Padé) → 2nd-order low-pass → lead–lag → PID → current command c [A]
//   c + u_ext → amplifier (1st-order current loop) → coil control current i [A] → force k_i i
//
// u_ext is the external command input of the closed loop (the MHAVC current of Eq. 4.6, or a test
// signal for the sensitivity function). Every element except the PID is optional. The chain is
// SISO and linear, so the order of the filters does not change the loop's transfer function; it is
// fixed here so that the internal states have a documented meaning.

#include <optional>
#include <string>

#include "design/control/controller_blocks.h"
#include "design/control/siso_block.h"

namespace design::control {

/// Options of one axis's chain. The defaults are the thesis's analog PID design for
/// Configuration I (kp* = 15000 A/m, kd* = 175 A·s/m, kI* = 1000 A/(m·s)) with no other element.
struct AxisControllerOptions {
  /// The PID law of Eq. 4.7.
  PidOptions pid{15000.0, 175.0, 1000.0, 0.0};
  /// Sampling/computation delay of a digital controller (Padé equivalent); none if unset.
  std::optional<PadeDelayOptions> delay{};
  /// Second-order low-pass in the feedback path (Table 7.3: 800 Hz, ζ 0.707); none if unset.
  std::optional<SecondOrderLowPassOptions> low_pass{};
  /// Lead–lag compensator (Table 7.3: zero 100 Hz, pole 200 Hz); none if unset.
  std::optional<LeadLagOptions> lead_lag{};
  /// Current-loop bandwidth of the power amplifier (Table 6.2: 550 Hz); ideal if unset.
  std::optional<FirstOrderLowPassOptions> amplifier{};

  /// Checks every present element; the message names the element and its field.
  bool IsValid(std::string* error) const;
};

/// One axis's chain as two blocks: `controller` from sensor displacement y [m] to current command
/// c [A] (negative-feedback sign included, may carry a pure derivative), and `amplifier` from the
/// total command c + u_ext to the coil control current i [A] (proper; the unit gain when ideal).
/// Any hand-made SisoBlock pair can be used in the closed loop as well.
struct AxisController {
  SisoBlock controller{StaticGain(0.0)};  ///< y [m] → c [A]
  SisoBlock amplifier{StaticGain(1.0)};   ///< c + u_ext [A] → i [A], proper (E = 0)
};

/// Builds the chain of AxisControllerOptions: controller = delay → low-pass → lead–lag → PID.
AxisController MakeAxisController(const AxisControllerOptions& options);

}  // namespace design::control
