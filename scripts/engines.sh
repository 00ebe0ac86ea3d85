# Sourced by the wasm test and bench scripts: where each JavaScript engine's WebDriver server is
# and how wasm-bindgen-test-runner is pointed at it. `scripts/setup.sh` installs all of them.
# The runner picks its driver from the first of GECKODRIVER, SAFARIDRIVER, CHROMEDRIVER that is
# set, so each run sets exactly one (`env -u` clears the others).

ENGINES=(node chromium firefox webkit)

chromium_bin=$(command -v chromium || command -v chromium-browser || echo /usr/bin/chromium)
firefox_bin=$(command -v firefox-esr || command -v firefox || echo /usr/bin/firefox-esr)
geckodriver_bin=$(command -v geckodriver || echo "$HOME/.cargo/bin/geckodriver")

# JavaScriptCore's options for every WebKit run, as `env` arguments: scripts/webkit.env, which
# tests/browser/webdriver.mjs reads too, lists them and says why.
webkit_jsc_env=()
while IFS= read -r line; do
  case "$line" in '' | '#'*) continue ;; esac
  [[ "$line" =~ ^JSC_[A-Za-z0-9_]+=[^[:space:]]+$ ]] || {
    echo "scripts/webkit.env: not JSC_name=value: $line" >&2
    return 1
  }
  webkit_jsc_env+=("$line")
done <"$(dirname "${BASH_SOURCE[0]}")/webkit.env"

# The wasm test binaries CI runs in every engine (scripts/check.d/20-wasm-tests.sh), and that
# scripts/webkit-soak.sh repeats in WebKit.
WASM_TESTS=(--test golden --test web_api --test refine --test path --test train)

# What the runner prints in "Running headless tests in <name>" for each browser engine.
engine_runner_name() {
  case "$1" in
    chromium) echo Chrome ;;
    firefox) echo Firefox ;;
    webkit) echo Safari ;; # WebKitWebDriver speaks safaridriver's protocol
  esac
}

engine_version() {
  case "$1" in
    node) echo "Node $(node --version)" ;;
    chromium) "$chromium_bin" --version 2>/dev/null | head -1 ;;
    firefox) "$firefox_bin" --version 2>/dev/null | head -1 ;;
    webkit) echo "WebKitGTK $(dpkg-query -W -f='${Version}' webkit2gtk-driver 2>/dev/null) (MiniBrowser, Xvfb)" ;;
  esac
}

# run_wasm_tests ENGINE WORKDIR CARGO-TEST-ARGS...: `cargo test --release --target wasm32` in ENGINE.
run_wasm_tests() {
  local engine=$1 work=$2
  shift 2
  local clear=(env -u GECKODRIVER -u SAFARIDRIVER -u CHROMEDRIVER -u WASM_BINDGEN_USE_BROWSER)
  case "$engine" in
    node)
      "${clear[@]}" cargo test --release --target wasm32-unknown-unknown "$@" ;;
    chromium)
      cat >"$work/chromium.json" <<JSON
{
  "goog:chromeOptions": {
    "binary": "$chromium_bin",
    "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--no-first-run"]
  }
}
JSON
      "${clear[@]}" CHROMEDRIVER=${CHROMEDRIVER_BIN:-/usr/bin/chromedriver} WASM_BINDGEN_USE_BROWSER=1 \
        WASM_BINDGEN_TEST_WEBDRIVER_JSON="$work/chromium.json" \
        cargo test --release --target wasm32-unknown-unknown "$@" ;;
    firefox)
      # The runner adds -headless itself.
      cat >"$work/firefox.json" <<JSON
{ "moz:firefoxOptions": { "binary": "$firefox_bin", "prefs": { "app.update.enabled": false } } }
JSON
      "${clear[@]}" GECKODRIVER="$geckodriver_bin" WASM_BINDGEN_USE_BROWSER=1 \
        WASM_BINDGEN_TEST_WEBDRIVER_JSON="$work/firefox.json" \
        cargo test --release --target wasm32-unknown-unknown "$@" ;;
    webkit)
      # With no capabilities WebKitWebDriver starts MiniBrowser in automation mode; it needs a
      # display, so Xvfb provides one. MiniBrowser's web process inherits the JSC options.
      "${clear[@]}" "${webkit_jsc_env[@]}" SAFARIDRIVER=/usr/bin/WebKitWebDriver WASM_BINDGEN_USE_BROWSER=1 \
        xvfb-run -a cargo test --release --target wasm32-unknown-unknown "$@" ;;
  esac
}
