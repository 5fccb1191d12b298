# Jupyter Book 1.x configuration of the slipgait book.
#
# Do not run `jupyter-book build book` directly: build with `python book/build.py`.
# The script stages a copy of this folder (plus the notebooks of ../notebooks, a TOC
# reduced to the pages that exist and the MathJax files installed by npm) under
# <out>/_build/source and builds that copy; see book/build.py.
#
# The book must build and display offline: nothing here may load a script, style sheet
# or font from the network (no CDN, no launch/repository buttons, no comments, no analytics).

title: slipgait
author: slipgait developers
copyright: "2026"
logo: ""

# Only pages listed in the (staged) _toc.yml are built.
only_build_toc_files: true
exclude_patterns: [_build, _vendor, _mathjax_extra, "**/node_modules", "**.ipynb_checkpoints"]

execute:
  # Notebooks read the workflow's datasets from $SLIPGAIT_RESULTS (set by build.py) and
  # are re-executed on every build, so the book always shows the current results.
  # build.py executes them itself, --jobs at a time, with the settings below, into a new
  # jupyter-cache, and its staged copy of this file says `execute_notebooks: cache` (myst-nb
  # takes the outputs from there). "off" here: build.py executes nothing either.
  execute_notebooks: force
  allow_errors: false  # a cell that raises fails the build
  timeout: 900  # [s] per cell
  run_in_temp: false  # cwd of a notebook is its staged folder
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - substitution

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_multitoc_numbering: true
  home_page_in_navbar: true
  extra_footer: ""
  announcement: ""
  analytics:
    google_analytics_id: ""
    plausible_analytics_domain: ""
  comments:
    hypothesis: false
    utterances: false

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""
  deepnote_url: ""
  thebe: false

repository:
  url: ""
  path_to_book: book
  branch: main

latex:
  latex_engine: pdflatex
  use_jupyterbook_latex: false

sphinx:
  recursive_update: true  # merge `config` below into Jupyter Book's Sphinx settings
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
  local_extensions:
    plain_docstrings: _ext  # book/_ext/plain_docstrings.py: |x| in docstrings is |x|
    api_reference: _ext  # book/_ext/api_reference.py: the api-modules directive of api.md
  config:
    # Jupyter Book's default extensions without sphinx_thebe, which writes the CDN address
    # of thebe (unpkg.com) into every page, plus the ones this book uses. This list
    # replaces the default one, so extra_extensions and local_extensions are repeated.
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_comments
      - sphinx_external_toc
      - sphinx.ext.intersphinx
      - sphinx_design
      - sphinx_book_theme
      - sphinx.ext.autodoc
      - sphinx.ext.autosummary
      - sphinx.ext.napoleon
      - plain_docstrings
      - api_reference
    # MathJax 3 from npm (book/package.json). build.py links the package's es5/ folder
    # into <staged source>/_mathjax_extra/_static/mathjax/, html_extra_path copies it into
    # the HTML root, and Sphinx prefixes mathjax_path with _static/, so every page loads
    # _static/mathjax/tex-mml-chtml.js by a relative URL. (Not html_static_path: Jupyter
    # Book would add every .js file found there to every page.)
    mathjax_path: mathjax/tex-mml-chtml.js
    html_extra_path: [_mathjax_extra]
    # The book's own style sheet, book/_static/slipgait.css (wide tables scroll inside the
    # article column, cells wrap). Jupyter Book adds book/_static to html_static_path and
    # every .css file in it to html_css_files by itself, so neither is listed here (a second
    # entry would link the sheet twice); keep only style sheets in that folder, no .js.
    # myst-nb would load require.js and the ipywidgets manager from CDNs for widget output.
    nb_ipywidgets_js: {}
    # Markdown displayed by a cell (IPython.display.Markdown) is parsed as MyST, with tables.
    nb_render_markdown_format: myst
    # Jupyter Book turns on the intersphinx extension; it must never fetch inventories.
    intersphinx_mapping: {}
    intersphinx_disabled_reftypes: ["*"]
    # Light by default (the figures have white backgrounds); without it the theme's
    # script logs "invalid theme mode" as a console error on a first visit.
    html_context:
      default_mode: light
    html_theme_options:
      use_download_button: true
      use_fullscreen_button: true
      use_source_button: false
      use_repository_button: false
      use_issues_button: false
      use_edit_page_button: false
      launch_buttons:
        binderhub_url: ""
        jupyterhub_url: ""
        colab_url: ""
        deepnote_url: ""
        thebe: false
    autodoc_member_order: bysource
    autodoc_typehints: description
    autodoc_default_options:
      members: true
      undoc-members: false
    autosummary_generate: false
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_rtype: false
    napoleon_use_ivar: true  # Attributes sections as fields, not duplicate entries
    suppress_warnings: ["myst.domains"]
