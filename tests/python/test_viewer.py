"""The browser view in a real browser: headless Chromium (Debian's, driven by Selenium with
chromedriver) opens the page a vantage-server serves, against a session vantage-sim made. The
session list shows it, the voxels drawn are GetVoxels' occupied ones, the plot has one point per
scan, a screenshot shows the model in the occupied colour and the frusta; a wrong token gets a
clear message and no data, and another tenant sees no session."""

import hashlib
import io
import os
import shutil
import subprocess
import tempfile
import unittest

from PIL import Image
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select, WebDriverWait

from vantage_client import VantageClient, pb

VIEWS = 3


def sha256(text):
    return hashlib.sha256(text.encode()).hexdigest()


class ViewerInChromium(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="vantage-viewer-")
        auth = os.path.join(cls.folder, "auth.yaml")
        with open(auth, "w") as file:
            file.write("tenants:\n  - name: alice\n    token_sha256: %s\n"
                       "  - name: bob\n    token_sha256: %s\n"
                       % (sha256("alice-token"), sha256("bob-token")))
        cls.server = subprocess.Popen(
            [os.environ["VANTAGE_SERVER"], "--listen", "127.0.0.1:0", "--threads", "2",
             "--auth-file", auth, "--metrics-listen", "127.0.0.1:0"],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        grpc_line, http_line = cls.server.stdout.readline(), cls.server.stdout.readline()
        assert "listening on" in grpc_line and "metrics on" in http_line, (grpc_line, http_line)
        cls.address, cls.http = grpc_line.split()[-1], http_line.split()[-1]
        sim = subprocess.run(
            [os.environ["VANTAGE_SIM"], "--server", cls.address, "--object", "box",
             "--size", "0.3", "--max-views", str(VIEWS), "--keep-session"],
            env=dict(os.environ, VANTAGE_TOKEN="alice-token"), capture_output=True, text=True,
            timeout=300)
        assert sim.returncode == 0, sim.stdout + sim.stderr
        kept = [line for line in sim.stdout.splitlines() if "kept on the server" in line]
        assert kept, sim.stdout
        cls.session = kept[0].split()[1]
        with VantageClient(cls.address, token="alice-token") as client:
            cls.occupied = len(client.get_voxels(cls.session, [pb.VOXEL_CLASS_OCCUPIED]))
            cls.frontier = len(client.get_voxels(cls.session, [pb.VOXEL_CLASS_FRONTIER_UNKNOWN]))

        options = webdriver.ChromeOptions()
        for flag in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                     "--disable-background-networking", "--disable-component-update",
                     "--disable-sync", "--no-first-run", "--disable-quic",
                     "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                     "--window-size=1200,800", "--user-data-dir=" + cls.folder + "/chromium"):
            options.add_argument(flag)
        options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
        service = Service(executable_path=shutil.which("chromedriver") or "/usr/bin/chromedriver")
        cls.browser = webdriver.Chrome(service=service, options=options)

    @classmethod
    def tearDownClass(cls):
        cls.browser.quit()
        cls.server.terminate()
        assert cls.server.wait(timeout=30) == 0
        shutil.rmtree(cls.folder, ignore_errors=True)

    def open_with(self, token):
        self.browser.get("http://%s/" % self.http)
        field = self.browser.find_element(By.ID, "token")
        field.clear()
        field.send_keys(token)
        # The page reads the token on change (leaving the field).
        self.browser.execute_script(
            "document.getElementById('token').dispatchEvent(new Event('change'))")

    def wait_for(self, condition, what):
        # Each poll of the page is an event the page itself counts (data-refreshed).
        WebDriverWait(self.browser, 60, poll_frequency=0.1).until(
            lambda browser: condition(browser), message=what)

    def text(self, element_id):
        return self.browser.find_element(By.ID, element_id).text

    def test_the_session_its_voxels_plot_and_frusta_are_drawn(self):
        self.assertGreater(self.occupied, 0)
        self.open_with("alice-token")
        self.wait_for(lambda b: self.session in self.text("sessions"), "the session listed")
        self.wait_for(lambda b: b.find_element(By.ID, "voxel-count").get_attribute("data-count")
                      == str(self.occupied), "the voxels drawn")
        self.assertEqual(self.browser.find_element(By.ID, "plot").get_attribute("data-points"),
                         str(VIEWS))
        self.assertIn("%d views taken" % VIEWS, self.text("scan-count"))
        self.assertEqual(self.text("error"), "")
        screenshot = Image.open(io.BytesIO(self.browser.get_screenshot_as_png())).convert("RGB")
        path = os.environ.get("VANTAGE_VIEWER_SCREENSHOT")
        if path:
            screenshot.save(path)
        scene = self.browser.find_element(By.ID, "scene").rect
        box = tuple(int(v) for v in (scene["x"], scene["y"], scene["x"] + scene["width"],
                                     scene["y"] + scene["height"]))
        pixels = list(screenshot.crop(box).getdata())
        # The occupied colour (d9822b, lit): orange, red well above blue.
        orange = sum(1 for r, g, b in pixels if r > 120 and r - b > 90 and r > g > b)
        # The views taken: grey lines (555555); the plan's views: saturated yellow to blue.
        grey = sum(1 for r, g, b in pixels if 60 < r < 120 and abs(r - g) < 8 and abs(g - b) < 8)
        self.assertGreater(orange, 500, "the model is not drawn")
        self.assertGreater(grey, 20, "the frusta of the views taken are not drawn")
        # The frontier on request: GetVoxels' frontier unknown voxels.
        self.assertGreater(self.frontier, 0)
        Select(self.browser.find_element(By.ID, "voxel-class")).select_by_value("frontier")
        self.wait_for(lambda b: b.find_element(By.ID, "voxel-count").get_attribute("data-count")
                      == str(self.frontier), "the frontier voxels drawn")

    def test_a_wrong_token_gets_a_message_and_no_data(self):
        self.open_with("not-a-token")
        self.wait_for(lambda b: "token was refused" in self.text("error"), "the message")
        self.assertEqual(self.text("session-count"), "0")
        self.assertEqual(self.text("sessions"), "")
        self.assertNotIn(self.session, self.browser.page_source)

    def test_another_tenant_sees_no_session(self):
        self.open_with("bob-token")
        self.wait_for(lambda b: int(b.find_element(By.TAG_NAME, "body")
                                    .get_attribute("data-refreshed") or 0) >= 2,
                      "two refreshes")
        self.assertEqual(self.text("session-count"), "0")
        self.assertNotIn(self.session, self.browser.page_source)


if __name__ == "__main__":
    unittest.main()
