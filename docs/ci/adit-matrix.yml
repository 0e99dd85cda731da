# GitHub Actions: every push runs the scenario matrix on a Debian 12 container and publishes
# the JUnit results. Copy to .github/workflows/adit-matrix.yml in your repository.
name: adit scenario matrix
on: [push, pull_request]
jobs:
  matrix:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 90
    steps:
      - run: apt-get update && apt-get install -y git ca-certificates
      - uses: actions/checkout@v4
      - name: Build adit (Release)
        run: |
          ./tools/install-deps.sh
          cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DADIT_BUILD_TESTS=OFF
          cmake --build build -j"$(nproc)"
      - name: Run the matrix
        # every combination of each scenario's matrix { } axes, minus its exclusions, in
        # parallel workers; exit 0 only when all pass
        run: ./build/adit matrix scenarios/*.lua scenarios/examples/*.lua --jobs "$(nproc)" --out runs/matrix --timeout 1800
      - name: Keep the reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: adit-matrix
          path: runs/matrix
      - name: Publish the JUnit results
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: runs/matrix/junit.xml
