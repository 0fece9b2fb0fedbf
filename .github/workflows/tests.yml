# The README's test command on the supported Python versions (pyproject: >= 3.11).
# .ci/run does the same on one interpreter for the project's own CI.
name: tests
on:
  push:
  pull_request:
jobs:
  test:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        python-version: ["3.11", "3.12", "3.13"]
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python-version }}
      - name: Install
        run: python -m pip install -e ".[test]"
      - name: Lint
        run: ruff check . && ruff format --check .
      - name: Test
        run: python -m pytest
