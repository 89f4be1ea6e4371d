# Table of contents of "Control Notebooks" (Jupyter Book 1.x, sphinx-external-toc).
# Notebook entries are `notebooks/<name>` (no extension): book/notebooks is a
# symlink to the repository's notebooks/ directory (see _config.yml).
# Only files listed here are built (only_build_toc_files: true), so a new
# notebook must be added here; tests/test_book_browser.py checks that every
# notebooks/*.ipynb has a page.
format: jb-book
root: intro
defaults:
  numbered: true
parts:
  - caption: Numerical simulation and the phase plane
    numbered: true
    chapters:
      - file: notebooks/01-numerical-integration
      - file: notebooks/02-inverted-pendulum
      - file: notebooks/03-vector-fields
      - file: notebooks/04-non-uniqueness
      - file: notebooks/05-lyapunov-level-sets
  - caption: Lyapunov design and Jurdjevic–Quinn
    numbered: true
    chapters:
      - file: notebooks/06-jurdjevic-quinn
      - file: notebooks/07-lotka-volterra-control
  - caption: Feedback linearization
    numbered: true
    chapters:
      - file: notebooks/08-unicycle-feedback-linearization
      - file: notebooks/09-rov-depth-pitch
  - caption: Passivity-based control of Euler–Lagrange systems
    numbered: true
    chapters:
      - file: notebooks/10-phantom-arm-model
      - file: notebooks/11-passivity-tracking
  - caption: The quadcopter
    numbered: true
    chapters:
      - file: notebooks/12-quadcopter-model
      - file: notebooks/13-quadcopter-pid
      - file: notebooks/14-quadcopter-lmi-synthesis
      - file: notebooks/15-quadcopter-gusts
      - file: notebooks/16-quadcopter-multi-objective
      - file: notebooks/17-quadcopter-pole-regions
      - file: notebooks/18-lpv-gain-scheduling
  - caption: Conclusions
    numbered: true
    chapters:
      - file: notebooks/19-conclusions
  - caption: Appendices
    numbered: false
    chapters:
      - file: lmi-practice
      - file: python-control
      - file: source-notes
  - caption: Back matter
    numbered: false
    chapters:
      - file: references
