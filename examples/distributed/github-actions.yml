# A GitHub Actions workflow that runs a valo suite as a matrix of shards, then merges them into
# one results.json, junit.xml and report (docs/suite.md, "Shards on a CI fleet"). Copy it to
# .github/workflows/valo.yml. Each shard job gets VALO_SHARD from the matrix; --shard auto reads it.
name: valo
on: [push, pull_request]
env:
  SUITE: data/suites/default.json
  VALO: build/release/app/valo
jobs:
  shard:
    runs-on: ubuntu-latest
    container: debian:12
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3, 4]
    env:
      VALO_SHARD: ${{ matrix.shard }}/4
    steps:
      - uses: actions/checkout@v4
      - name: Build valo
        run: scripts/install-deps.sh && cmake --preset release && cmake --build --preset release
      # References are content-addressed: every shard and every run can share one cache.
      - uses: actions/cache@v4
        with:
          path: valo-cache
          key: valo-references-${{ github.run_id }}-${{ matrix.shard }}
          restore-keys: valo-references-
      - name: Run the shard
        # A failed gate (exit 1) must not stop the merge; bad input (exit 2) must. The merge job
        # annotates the pull request (--ci auto there), the shards not (--ci none).
        run: |
          status=0
          "$VALO" suite "$SUITE" -o "out/shard-${{ matrix.shard }}" --shard auto --cache valo-cache -q --ci none || status=$?
          test "$status" -le 1
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: out/shard-${{ matrix.shard }}
  merge:
    needs: shard
    if: always()
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - name: Build valo
        run: scripts/install-deps.sh && cmake --preset release && cmake --build --preset release
      - uses: actions/download-artifact@v4
        with:
          path: out
      - name: Merge the shards
        # Annotations of the failing cases and a summary of the run in $GITHUB_STEP_SUMMARY
        # (docs/gating.md).
        run: |
          "$VALO" merge out/shard-* -o out/all
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: valo-report
          path: out/all
