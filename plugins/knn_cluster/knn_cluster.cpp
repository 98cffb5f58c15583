// Isolation strategy 'knn_cluster' (thesis sec. 3.3-3.4; see docs/isolation.md).
#include "triad_strategy.hpp"

using Strategy = fdi_plugins::TriadStrategy<fdi_plugins::Fifth::knn_cluster>;
FDI_DEFINE_PLUGIN(Strategy, "knn_cluster")
