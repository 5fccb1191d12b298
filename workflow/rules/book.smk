# Last stage: the Jupyter Book (book/build.py), built offline with warnings as errors from
# the notebooks, which read every other stage's outputs. The HTML lands in
# book/_build/html/ of the working directory; the notebooks are executed `threads` at a time.
# The package's modules are sources too: the API page is generated from their docstrings.

REPO_DIR = Path(workflow.basedir).resolve().parent
BOOK_SOURCES = sorted(
    str(p)
    for pattern in (
        "notebooks/*.md",
        "book/*.md",
        "book/*.yml",
        "book/_ext/*.py",
        "src/slipgait/**/*.py",
    )
    for p in REPO_DIR.glob(pattern)
)


rule book:
    input:
        targets=final_targets(PER_SET_TARGETS, GLOBAL_TARGETS),
        sources=BOOK_SOURCES,
    output:
        "book/_build/html/index.html",
    log:
        results_path(log_name("book")),
    benchmark:
        results_path(benchmark_name("book")),
    params:
        # the results folder and the build root (book/ of the working directory)
        results=lambda wildcards: RESULTS,
        energy=config["book_energy"],
        out=lambda wildcards, output: str(Path(output[0]).parents[2]),
    # notebooks executed this many at a time (book/build.py --jobs); nothing else runs then
    threads: 2
    resources:
        mem_mb=lambda wildcards, attempt: 4000 * attempt,
        runtime=lambda wildcards, attempt: 30 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/book.py"
