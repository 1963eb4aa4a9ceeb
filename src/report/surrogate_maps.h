#pragma once
// What the surrogate learned, for an optimisation's report: the ball-size and fin-height
// trade-off the users asked for. For each ball size, maps of the posterior mean and standard
// deviation of the objective and of E_W over two free variables (fin height and N/Nc where both
// are free), the third at that size's best design, with the evaluated designs of the size
// overlaid; then E_W and the grinding time against ball size at each size's best design.
// Gaussian processes are fitted again from the journal's exploration records (seeded as the
// optimiser's), so the report needs nothing but the run directory.
#include "report/charts.h"
#include "report/report_document.h"
#include "study/record.h"
#include "study/study.h"

namespace millopt::report {

void add_surrogate_maps(ReportDocument& doc, Figures& fig, const study::Study& study,
                        const std::vector<study::Record>& explored);
void add_ball_size_tradeoff(ReportDocument& doc, Figures& fig, const study::Study& study,
                            const std::vector<study::Record>& explored);

}  // namespace millopt::report
