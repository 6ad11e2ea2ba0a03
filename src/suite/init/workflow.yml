# Written by `xcheck init` (impact-xcheck {version}). On every push and pull request:
# - check: every scene of scenes/ through every engine, judged against exact impact mechanics and against the
#   known deviations in deviations.toml; the verdicts as JUnit (an artifact) and as the job's summary page.
#   Fails on a regression, an improvement, a new deviation, a record without a finding, or a scene that was
#   not compared (no engine, or an exact side that ended early).
# - sweep: run time against error for scenes/{scene}.toml over the grid sweep.toml, split over a matrix of
#   {shards} jobs (--shard i/{shards}); merge joins the shards into one table with its figures.
name: xcheck

on:
  push:
  pull_request:

env:
  CARGO_TERM_COLOR: always

jobs:
  check:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - name: Install xcheck
        # The version that wrote this workflow; or `cargo install --locked --git URL` for an unreleased one.
        run: cargo install --locked impact-xcheck@{version}
      - name: Validate the scenes
        run: xcheck validate scenes
      - name: Judge the scenes
        run: xcheck check scenes --deviations deviations.toml --junit xcheck-junit.xml --markdown "$GITHUB_STEP_SUMMARY"
      - name: Keep the verdicts
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: xcheck-junit
          path: xcheck-junit.xml

  sweep:
    runs-on: ubuntu-latest
    strategy:
      matrix:
        shard: [{shard_list}]
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - name: Install xcheck
        run: cargo install --locked impact-xcheck@{version}
      - name: Sweep one shard of the grid
        run: xcheck sweep scenes/{scene}.toml --grid sweep.toml --shard ${{ matrix.shard }}/{shards} --out sweep
      - uses: actions/upload-artifact@v4
        with:
          name: sweep-shard-${{ matrix.shard }}
          path: sweep/sweep.shard-${{ matrix.shard }}-of-{shards}.csv

  merge:
    needs: sweep
    runs-on: ubuntu-latest
    steps:
      - uses: dtolnay/rust-toolchain@stable
      - name: Install xcheck
        run: cargo install --locked impact-xcheck@{version}
      - uses: actions/download-artifact@v4
        with:
          pattern: sweep-shard-*
          path: sweep
          merge-multiple: true
      - name: Join the shards
        run: xcheck merge sweep/sweep.shard-*-of-{shards}.csv -o sweep/sweep.csv
      - uses: actions/upload-artifact@v4
        with:
          name: sweep
          path: sweep/
