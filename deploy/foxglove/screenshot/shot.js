// Opens the local Foxglove Studio host with the recording and the walk layout in the Debian
// chromium (puppeteer-core, no downloaded browser), seeks to the push and takes a 1600x1000
// screenshot. Run inside the loopback-only network namespace. Usage: node shot.js URL OUT.png [waitSeconds]
const puppeteer = require("puppeteer-core");
const [url, out, waitS = "25"] = process.argv.slice(2);
(async () => {
  const browser = await puppeteer.launch({
    executablePath: "/usr/bin/chromium", headless: true,
    args: ["--no-sandbox", "--no-first-run", "--disable-background-networking", "--disable-component-update",
      "--disable-sync", "--disable-default-apps", "--metrics-recording-only", "--no-pings", "--disable-domain-reliability",
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist", "--window-size=1600,1000"],
    defaultViewport: { width: 1600, height: 1000 },
  });
  const page = await browser.newPage();
  page.on("console", (m) => { const t = m.text(); if (m.type() === "error" || m.type() === "warn" || /App rendered|host failed/.test(t)) console.log(`[console.${m.type()}]`, t.slice(0, 400)); });
  page.on("pageerror", (e) => console.log("[pageerror]", String(e).slice(0, 400)));
  page.on("requestfailed", (r) => console.log("[requestfailed]", r.url().slice(0, 200), r.failure()?.errorText));
  await page.goto(url, { waitUntil: "load", timeout: 60000 });
  const t0 = Date.now();
  while (Date.now() - t0 < Number(waitS) * 1000) {
    await new Promise((r) => setTimeout(r, 5000));
    console.log(`t+${((Date.now() - t0) / 1000).toFixed(0)} s`);
  }
  // dismiss the 3D panel's one-time hint ("Open settings to configure topics and layers")
  const dismissed = await page.evaluate(() => {
    const el = [...document.querySelectorAll("div, p, span")].find((e) => e.childElementCount === 0 && /Open settings to configure/.test(e.textContent));
    let n = el; for (let i = 0; n && i < 5; i++, n = n.parentElement) { const b = n.querySelector("button"); if (b) { b.click(); return true; } }
    return false;
  });
  console.log("hint dismissed:", dismissed);
  await new Promise((r) => setTimeout(r, 1500));
  const withSidebar = out.replace(/\.png$/, "-sidebar.png");
  await page.screenshot({ path: withSidebar });
  console.log("wrote", withSidebar);
  // close the left sidebar (click the selected "Data source" tab) so the layout gets the window
  await page.click('button[title="Data source"]');
  await new Promise((r) => setTimeout(r, 4000));
  await page.screenshot({ path: out });
  console.log("wrote", out);
  await browser.close();
})().catch((e) => { console.error(e); process.exit(1); });
