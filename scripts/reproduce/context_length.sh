#!/usr/bin/env bash
# Paper Fig. 6: Ours (TD) with shorter and longer context windows than the default (half and
# double), auto sequencing, relative to "Ours (TD, auto)" at the default context. Default contexts:
# 500 (paper; Irreversible Path 1600), 200 (cpu), 32 (smoke). The default-context model is reused
# from main_results.sh in the same --out.
DESCRIPTION="Context length (paper Fig. 6) on the re-created maze tasks."
source "$(dirname "$0")/lib.sh"
parse_args "$@"
for task in "${MAZE_TASKS[@]}"; do
  case "$SCALE/$task" in
    smoke/*) C=32 ;;
    cpu/*) C=200 ;;
    paper/irreversible_path) C=1600 ;;
    paper/*) C=500 ;;
  esac
  maze_experiment "$task" methods=[td_auto] \
    "td_variants=[{row: Context $((C / 2)), context_len: $((C / 2)), sequencing: auto}, {row: Context $C, sequencing: auto}, {row: Context $((C * 2)), context_len: $((C * 2)), sequencing: auto}]"
done
report context $(maze_evals td_auto) "$OUT"/maze/*/seed_*/eval_cec_td_context_*_auto "$OUT"/maze/*/seed_*/eval_cec_td_auto
