// Opens the live page in headless chromium and uses it as a person would: the state updates,
// the 3-D view (three.js on WebGL, fed by the Foxglove channels) draws the robot and keeps
// drawing, the "plan" button starts a plan job that the page shows succeeded, "execute" runs it to
// success, and a screenshot is saved.
//   node browser_check.mjs <http-base-url> <screenshot.png>
import { chromium } from "playwright-core";

const [base, screenshot] = process.argv.slice(2);
if (!base || !screenshot) {
  console.error("usage: node browser_check.mjs <http-base-url> <screenshot.png>");
  process.exit(2);
}

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exit(1);
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox"],  // CI runs as root
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const errors = [];
  page.on("pageerror", (error) => errors.push(String(error)));
  await page.goto(base + "/");
  await page.waitForFunction(() => document.getElementById("status").textContent === "live",
                             null, { timeout: 15000 }).catch(() => fail("the stream never went live"));
  const simTime = () => page.evaluate(() => Number(document.body.dataset.simTime ?? "NaN"));
  await page.waitForFunction(() => Number(document.body.dataset.simTime) > 0, null, { timeout: 10000 })
    .catch(() => fail("no state arrived"));
  // The state keeps coming: a later sim time arrives within a few seconds (not a fixed 500 ms:
  // in headless chromium on 2 cores, software WebGL compiling the 3-D view's shaders holds the
  // page's one thread for a moment, and the messages queue behind it).
  const advances = async (what) => {
    const t0 = await simTime();
    await page.waitForFunction((t) => Number(document.body.dataset.simTime) > t, t0, { timeout: 8000 })
      .catch(() => fail(`the state does not update ${what}`));
  };
  await advances("after the first message");

  // The 3-D view: the robot's and the scene's entities from /scene, placed by /tf, and frames
  // being drawn that are not a blank canvas.
  const dataset = (key) => page.evaluate((k) => Number(document.body.dataset[k] ?? "NaN"), key);
  await page.waitForFunction(() => Number(document.body.dataset.scene3dVisible) >= 5, null, { timeout: 15000 })
    .catch(async () => fail(`the 3-D view shows no placed scene (status: ${await page.textContent("#view3d-status")})`));
  const shot = await page.locator("#view3d").screenshot();
  if (shot.length < 20000) fail(`the 3-D view looks blank (${shot.length} bytes of PNG)`);
  const frames = await dataset("frames3d");
  await page.waitForFunction((n) => Number(document.body.dataset.frames3d) > n, frames, { timeout: 8000 })
    .catch(() => {});
  if (!((await dataset("frames3d")) > frames)) fail("the 3-D view does not redraw");
  await advances("while the 3-D view draws");

  await page.click("#plan");
  const planRow = page.locator('#jobs div[data-status="succeeded"]', { hasText: "plan arm" }).first();
  await planRow.waitFor({ timeout: 30000 }).catch(() => fail("the plan never showed as succeeded"));
  await page.waitForFunction(() => !document.getElementById("execute").disabled, null, { timeout: 5000 })
    .catch(() => fail("execute stayed disabled after the plan"));
  await page.click("#execute");
  const executeRow = page.locator('#jobs div[data-status="succeeded"]', { hasText: "execute arm" }).first();
  await executeRow.waitFor({ timeout: 60000 }).catch(() => fail("the execution never showed as succeeded"));
  await page.waitForTimeout(300);  // a frame or two of the plots after it
  await page.screenshot({ path: screenshot, fullPage: true });
  if (errors.length) fail(`page errors: ${errors.join("; ")}`);
  console.log(`ok: state updates, plan and execution succeeded from the buttons; screenshot ${screenshot}`);
} finally {
  await browser.close();
}
