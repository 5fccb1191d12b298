# Table of contents of the slipgait book: every page, in reading order.
#
# book/build.py reads this file and writes a copy into the staged source that keeps only
# the pages whose file exists, so a chapter that has not been written yet is left out
# instead of breaking the build. Paths are relative to the staged source: files of
# book/ keep their names, files of the repository's notebooks/ folder are staged as
# notebooks/<name>. A notebook in notebooks/ that is missing here stops the build.
format: jb-book
root: intro
parts:
  - caption: The model
    chapters:
      - file: notebooks/model
  - caption: Findings
    chapters:
      - file: notebooks/finite_stability
      - file: notebooks/viability
      - file: notebooks/one_step
      - file: notebooks/transitions
      - file: notebooks/claims
      - file: notebooks/claims_variants
      - file: notebooks/transition_example
      - file: notebooks/fixed_points
      - file: notebooks/planner
      - file: notebooks/energy_study
      - file: notebooks/atlas
  - caption: Software
    chapters:
      - file: notebooks/performance
      - file: api
      - file: cli
      - file: reproduce
