// Isolation strategy 'five_principal' (thesis sec. 3.3-3.4; see docs/isolation.md).
#include "triad_strategy.hpp"

using Strategy = fdi_plugins::TriadStrategy<fdi_plugins::Fifth::five_principal>;
FDI_DEFINE_PLUGIN(Strategy, "five_principal")
