// The scene viewer in a real browser (Debian's chromium through npm's
// playwright-core): `node tests/browser/viewer.mjs OUT_DIR PAGE.html...`.
// For each page: no console errors, the canvas is drawn, play advances the
// time display and changes the picture, the slider seeks, and "edit objects"
// changes a color on the canvas. Screenshots go to OUT_DIR. Exits 1 on the
// first failure.
import { createRequire } from "node:module";
import { mkdirSync } from "node:fs";
import { basename, dirname, resolve } from "node:path";

const require = createRequire(process.env.NODE_MODULES_DIR + "/");
const { chromium } = require("playwright-core");

const [outDir, ...pages] = process.argv.slice(2);
mkdirSync(outDir, { recursive: true });

function check(ok, what) {
  if (!ok) {
    console.error(`FAILED: ${what}`);
    process.exit(1);
  }
  console.log(`ok: ${what}`);
}

// Pixels of the WebGL canvas: how many differ from the background, how many
// are close to `target` (an [r, g, b] in 0..255), and a hash of the picture.
const CANVAS_STATS = (target) => {
  const c = document.getElementById("view");
  const copy = document.createElement("canvas");
  copy.width = c.width;
  copy.height = c.height;
  const g = copy.getContext("2d");
  g.drawImage(c, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  const bg = [32, 36, 42];
  let drawn = 0, near = 0, hash = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 12) drawn++;
    if (target && Math.abs(d[i] - target[0]) < 60 && Math.abs(d[i + 1] - target[1]) < 60 && Math.abs(d[i + 2] - target[2]) < 60 && d[i + 1] > d[i] + 40) near++;
    hash = (hash * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
  }
  return { drawn, near, hash };
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
});
for (const page_file of pages) {
  const name = basename(dirname(resolve(page_file)));
  const page = await browser.newPage({ viewport: { width: 900, height: 600 } });
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto("file://" + resolve(page_file));
  await page.waitForFunction(() => window.rudyViewer && window.rudyViewer.ready, null, { timeout: 20000 });
  check(errors.length === 0, `${name}: no console errors (${errors.join("; ")})`);
  const first = await page.evaluate(CANVAS_STATS, null);
  check(first.drawn > 500, `${name}: the canvas is drawn (${first.drawn} pixels differ from the background)`);
  await page.screenshot({ path: `${outDir}/${name}-start.png` });

  const t0 = await page.textContent("#time");
  await page.click("#play");
  await page.waitForTimeout(1200);
  await page.click("#pause");
  const t1 = await page.textContent("#time");
  const moved = await page.evaluate(CANVAS_STATS, null);
  check(t1 !== t0, `${name}: play advances the time display (${t0} -> ${t1})`);
  check(moved.hash !== first.hash, `${name}: play changes the picture`);
  await page.screenshot({ path: `${outDir}/${name}-playing.png` });

  const times = await page.evaluate(() => window.rudyViewer.times);
  const k = Math.floor(times.length / 2);
  await page.evaluate((k) => {
    const s = document.getElementById("slider");
    s.value = String(k);
    s.dispatchEvent(new Event("input"));
  }, k);
  const t2 = await page.textContent("#time");
  check(t2 === `t = ${times[k].toFixed(3)} s`, `${name}: the slider seeks (${t2}, sample ${k})`);

  const beforeGreen = await page.evaluate(CANVAS_STATS, [0, 255, 0]);
  await page.click("#edit-objects");
  await page.selectOption("#edit-which", "0");
  await page.fill("#edit-color", "lime");
  await page.click("#edit-apply");
  const afterGreen = await page.evaluate(CANVAS_STATS, [0, 255, 0]);
  check(afterGreen.near > beforeGreen.near + 20, `${name}: "edit objects" turns a shape lime (${beforeGreen.near} -> ${afterGreen.near} green pixels)`);
  await page.screenshot({ path: `${outDir}/${name}-edited.png` });

  // A model's own camera gives another picture.
  const cameras = await page.$$eval("#view-from option", (o) => o.length - 1);
  if (cameras > 0) {
    const orbitView = await page.evaluate(CANVAS_STATS, null);
    await page.selectOption("#view-from", "0");
    const cameraView = await page.evaluate(CANVAS_STATS, null);
    check(cameraView.hash !== orbitView.hash && cameraView.drawn > 100, `${name}: the model's camera draws its own view`);
    await page.screenshot({ path: `${outDir}/${name}-camera.png` });
    await page.selectOption("#view-from", "-1");
  }

  await page.click("#show-model");
  const model = await page.inputValue("#model-json");
  check(JSON.parse(model).objects.length > 0, `${name}: "show model" gives the scene description`);
  check(errors.length === 0, `${name}: still no console errors (${errors.join("; ")})`);
  await page.close();
}
await browser.close();
