#!/usr/bin/env python3
"""The browser test of `vfbench play` (scripts/play-browser.sh runs it in CI).

Debian's chromium, headless, driven by chromedriver over the W3C WebDriver protocol (plain HTTP
and JSON, the standard library only): opens the page, sees the streamed views, practises under
the P = 2 fixture with a scripted person who reads only what the page shows (the felt force and
torque, the contact force, the clock) and presses keys, until a practice trial inserts (at most
five), ends the practice, plays the study's trial, answers the NASA-TLX and the SUS, and checks
the study folder for the records and the scores, and `vfbench people`'s table for the trial and
the answers beside the committed default study. Optionally saves a screenshot of the page
during the first practice trial.

The scripted person's rules are trial/tests/person.rs' `keys_yield`, which inserts in the first
three practice trials of participant 1 in the deterministic loop: descend (F); follow the felt
force's lateral part with A/D and S/W and the felt torque with J/L, K/I, E/Q, past a dead band
of 0.3 N (0.05 N in contact, with Shift for fine motion) and 0.02 or 0.03 N·m; stop pressing
above 6 N; stuck in contact for 1.5 s, lift (R) for 0.5 s and try again. The keys are real
keydown/keyup events dispatched on the page's window, 50 times a second.
"""

import argparse
import base64
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

PERSON = r"""
(() => {
  const $ = (id) => document.getElementById(id);
  const numbers = (id) => $(id).textContent.trim().split(/\s+/).map(Number);
  const held = new Set();
  const press = (key, on) => {
    if (on === held.has(key)) return;
    on ? held.add(key) : held.delete(key);
    window.dispatchEvent(new KeyboardEvent(on ? "keydown" : "keyup", { key: key, bubbles: true }));
  };
  const pair = (value, dead, plus, minus) => { press(plus, value > dead); press(minus, value < -dead); };
  let stuckSince = null, liftUntil = 0;
  window.__person = setInterval(() => {
    const running = $("step").textContent.includes("running");
    if (!running) { for (const k of [...held]) press(k, false); stuckSince = null; liftUntil = 0; return; }
    const f = numbers("felt"), m = numbers("felt-torque");
    const t = Number($("clock").textContent), contact = Number($("contact").textContent) > 0.5;
    stuckSince = contact ? (stuckSince === null ? t : stuckSince) : null;
    if (stuckSince !== null && t - stuckSince > 1.5) { liftUntil = t + 0.5; stuckSince = null; }
    const dead = contact ? 0.05 : 0.3;
    press("shift", contact);
    pair(f[0], dead, "d", "a");
    pair(f[1], dead, "w", "s");
    const vertical = t < liftUntil ? 1 : (f[2] > 6.0 ? 0 : -1);
    press("r", vertical > 0); press("f", vertical < 0);
    pair(m[0], 0.02, "l", "j");
    pair(m[1], 0.02, "i", "k");
    pair(m[2], 0.03, "q", "e");
  }, 20);
})();
"""


def accepts(port):
    try:
        socket.create_connection(("127.0.0.1", port), timeout=1).close()
        return True
    except OSError:
        return False


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriver:
    """The few W3C WebDriver commands the test needs."""

    def __init__(self, port):
        self.base = f"http://127.0.0.1:{port}"
        caps = {
            "capabilities": {
                "alwaysMatch": {
                    "browserName": "chrome",
                    "goog:chromeOptions": {
                        "binary": "/usr/bin/chromium",
                        # DESIGN.md / the machine's notes: headless without a sandbox as root,
                        # no background networking on a closed network.
                        "args": [
                            "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic",
                            "--no-first-run", "--disable-background-networking",
                            "--disable-component-update", "--disable-sync",
                            "--window-size=1280,1100",
                            f"--user-data-dir={tempfile.mkdtemp(prefix='vfbench-chromium-')}",
                        ],
                    },
                }
            }
        }
        self.session = self.call("POST", "/session", caps)["sessionId"]

    def call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(self.base + path, data=data, method=method, headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(request, timeout=60) as response:
            return json.loads(response.read())["value"]

    def s(self, method, path, body=None):
        return self.call(method, f"/session/{self.session}{path}", body)

    def go(self, url):
        self.s("POST", "/url", {"url": url})

    def js(self, script, *args):
        return self.s("POST", "/execute/sync", {"script": script, "args": list(args)})

    def click(self, element_id):
        element = self.s("POST", "/element", {"using": "css selector", "value": f"#{element_id}"})
        key = next(iter(element))
        self.s("POST", f"/element/{element[key]}/click", {})

    def screenshot(self, path):
        with open(path, "wb") as f:
            f.write(base64.b64decode(self.s("GET", "/screenshot")))

    def quit(self):
        try:
            self.call("DELETE", f"/session/{self.session}")
        except OSError:
            pass


def text(driver, element_id):
    return driver.js("return document.getElementById(arguments[0]).textContent;", element_id)


def wait(what, predicate, timeout_s):
    start = time.time()
    while time.time() - start < timeout_s:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"waited {timeout_s} s for {what}")


def step(driver):
    return driver.js("return document.getElementById('step').dataset.step || '';")


def play_one(driver, screenshot=None):
    """Starts a trial and waits for its end; returns how it ended."""
    before = text(driver, "last-end")
    driver.click("start")
    wait("the trial to run", lambda: "running" in text(driver, "step"), 10)
    if screenshot:
        time.sleep(3.0)
        driver.screenshot(screenshot)
    wait("the trial to end", lambda: "running" not in text(driver, "step"), 60)
    end = text(driver, "last-end")
    print(f"browser test: a trial ended: {end} (before: {before})")
    return end


def answer_questionnaires(driver):
    wait("the TLX", lambda: step(driver) == "tlx", 10)
    marks = [50, 20, 40, 30, 45, 10]
    driver.js(
        "arguments[0].forEach((v, i) => { const e = document.getElementById('tlx-' + i); e.value = v;"
        " e.dispatchEvent(new Event('input')); });",
        marks,
    )
    driver.click("tlx-submit")
    wait("the SUS", lambda: step(driver) == "sus", 10)
    for i, v in enumerate([4, 2, 5, 1, 4, 2, 3, 1, 4, 3]):
        driver.click(f"sus-{i}-{v}")
    driver.click("sus-submit")
    return [m // 5 for m in marks]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vfbench", default="target/release/vfbench")
    parser.add_argument("--screenshot", help="save a screenshot of the page during the first practice trial here")
    args = parser.parse_args()
    out = tempfile.mkdtemp(prefix="vfbench-play-browser-")
    port = free_port()
    log_path = os.path.join(out, "play.log")
    log = open(log_path, "w")
    server = subprocess.Popen(
        [args.vfbench, "play", "--person", "ci-browser", "--participant", "1", "--out", os.path.join(out, "study"),
         "--config", "play/tests/ci-study.json", "--practice", "prob-multi-modal",
         "--bind", f"127.0.0.1:{port}", "--exit-when-done-s", "1"],
        stdout=subprocess.DEVNULL, stderr=log,
    )
    driver_port = free_port()
    chromedriver = subprocess.Popen(["chromedriver", f"--port={driver_port}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    driver = None
    try:
        wait("vfbench play to listen", lambda: accepts(port) or server.poll() is not None, 60)
        assert server.poll() is None, open(log_path).read()
        url = f"http://127.0.0.1:{port}/"
        wait("chromedriver", lambda: accepts(driver_port), 20)
        driver = WebDriver(driver_port)
        driver.go(url)
        wait("streamed views", lambda: int(text(driver, "frames") or 0) >= 0 and step(driver) == "practice", 20)
        # The page's input mappings, as its axes() gives them to the 50 Hz sender.
        mapped = driver.js("""
            const pad = document.getElementById('pad'), r = pad.getBoundingClientRect();
            const x = r.left + 80, y = r.top + 80;
            pad.dispatchEvent(new MouseEvent('mousedown', {clientX: x, clientY: y, bubbles: true}));
            window.dispatchEvent(new MouseEvent('mousemove', {clientX: x + 30, clientY: y - 90}));
            const dragged = axes();
            window.dispatchEvent(new MouseEvent('mouseup', {}));
            window.dispatchEvent(new KeyboardEvent('keydown', {key: 'd'}));
            window.dispatchEvent(new KeyboardEvent('keydown', {key: 'F'}));
            const keys = axes();
            window.dispatchEvent(new KeyboardEvent('keyup', {key: 'd'}));
            window.dispatchEvent(new KeyboardEvent('keyup', {key: 'F'}));
            return [dragged, keys, axes()];""")
        assert mapped[0][:3] == [0.5, 1, 0], f"a drag of 30 px right and 90 px up: {mapped[0]}"
        assert mapped[1][:3] == [1, 0, -1], f"D and F held: {mapped[1]}"
        assert mapped[2] == [0] * 6, f"released: {mapped[2]}"
        driver.js(PERSON)
        ends = []
        for k in range(5):
            ends.append(play_one(driver, args.screenshot if k == 0 else None))
            if ends[-1] == "inserted":
                break
        assert int(text(driver, "frames")) >= 20, "the views were streamed"
        assert "inserted" in ends, f"no practice trial inserted: {ends}"
        driver.click("end-practice")
        wait("the study's first trial", lambda: step(driver) == "trial", 10)
        study_end = play_one(driver)
        marks = answer_questionnaires(driver)
        wait("the end of the session", lambda: step(driver) == "done", 10)
    except BaseException:
        server.kill()
        sys.stderr.write(open(log_path).read()[-4000:])
        raise
    finally:
        if driver:
            driver.quit()
        chromedriver.terminate()
    server.wait(timeout=30)
    out = os.path.join(out, "study")
    assert server.returncode == 0, f"vfbench play exited with {server.returncode}"
    records = [json.loads(l) for l in open(os.path.join(out, "trials.jsonl")) if l.strip()]
    practice = [json.loads(l) for l in open(os.path.join(out, "practice.jsonl")) if l.strip()]
    assert len(records) == 1 and len(practice) == len(ends), (len(records), len(practice), ends)
    person = records[0]["person"]
    assert person["operator"] == "person" and person["person_id"] == "ci-browser", person
    assert person["tlx"]["marks"] == marks, person
    assert person["sus"]["answers"] == [4, 2, 5, 1, 4, 2, 3, 1, 4, 3], person
    assert records[0]["metrics"]["reason"] == study_end, (records[0]["metrics"]["reason"], study_end)
    assert practice[ends.index("inserted")]["metrics"]["success"] is True
    # The report: the person's trial beside the committed default study.
    report = os.path.join(os.path.dirname(out), "people")
    subprocess.run([args.vfbench, "people", "--person", out, "--simulated", "results/study", "--out", report],
                   check=True, stdout=subprocess.DEVNULL)
    page = open(os.path.join(report, "people.md")).read()
    inserted = 1 if study_end == "inserted" else 0
    assert f"| prob-multi-modal | 1 | {inserted}/1 | 15 |" in page, page
    raw_tlx = sum(marks) / 6
    assert f"| {raw_tlx:.1f} | 5.9 (3.4) | 77.5 | 70.2 (15.6) |" in page, page
    print(f"browser test: practice {ends}, the study's trial {study_end}; records, answers and the people report in {out}")
    shutil.rmtree(os.path.dirname(out), ignore_errors=True)


if __name__ == "__main__":
    main()
