// Isolation strategy 'aux_sensor' (thesis sec. 3.3-3.4; see docs/isolation.md).
#include "triad_strategy.hpp"

using Strategy = fdi_plugins::TriadStrategy<fdi_plugins::Fifth::aux_sensor>;
FDI_DEFINE_PLUGIN(Strategy, "aux_sensor")
