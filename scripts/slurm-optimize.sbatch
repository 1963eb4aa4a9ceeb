#!/bin/bash
# millopt on a Slurm cluster: rank 0 coordinates (plans, journals), every other rank runs one
# evaluation at a time with OpenMP inside. Submit with the study and output folder:
#   sbatch --export=ALL,STUDY=studies/paper-300L-rocking-optimize.json,OUT=results/runs/300L scripts/slurm-optimize.sbatch
# Requeued (preemption, node failure) or resubmitted after its walltime, it resumes from the
# journal in $OUT: only the evaluations in flight are lost, and the resume says which.
#
# Sizing (docs/optimisation.md, "Where evaluations run"): threads per evaluation x evaluations per node = cores per node. One
# evaluation of a whole 60 L pot (7 870 balls) gains 1.4-1.7x from 1 to 2 threads, a large charge
# (40k-150k balls) 2.1-2.2x, while periodic slices and lab pots (a few hundred balls) gain nothing:
# there 2 workers x 1 thread gave 2.2-2.3x the evaluations an hour of 1 x 2 (bench/README.md).
# Evaluations in parallel scale almost perfectly. So prefer more ranks, with 1 thread each for
# sliced explorations and small pots and 2 or more for whole large pots, up to the study's
# optimizer.batch_size evaluations at once (more ranks than that sit idle). Rank 0 needs little
# CPU: --overcommit lets it share a core.
#SBATCH --job-name=millopt
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=2
#SBATCH --overcommit
#SBATCH --time=08:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=millopt-%j.log
set -euo pipefail
: "${STUDY:?set STUDY to the study file}" "${OUT:?set OUT to the output folder}"
export OMP_NUM_THREADS=$SLURM_CPUS_PER_TASK OMP_PLACES=cores OMP_PROC_BIND=close
resume=()
[[ -e $OUT/journal.jsonl ]] && resume=(--resume)
# Slurm sends SIGTERM at the walltime or on preemption: rank 0 then stops handing out evaluations
# and leaves the journal whole.
srun --kill-on-bad-exit=1 millopt optimize "$STUDY" --out "$OUT" --threads "$SLURM_CPUS_PER_TASK" "${resume[@]}"
