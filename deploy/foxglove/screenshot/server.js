// Static file server for the screenshot: / -> WORK/www/, /assets/ -> @foxglove/studio-base's built
// bundle, /vendor/ -> React 17 UMD builds. HTTP Range requests (the remote-file data source reads
// the MCAP by ranges) and CORS. Listens on 127.0.0.1 only. Usage: node server.js PORT WORK
const http = require("http"), fs = require("fs"), path = require("path");
const root = path.resolve(process.argv[3] ?? ".");
const mounts = [
  ["/assets/", path.join(root, "node_modules/@foxglove/studio-base/assets/")],
  ["/vendor/react/", path.join(root, "node_modules/react/umd/")],
  ["/vendor/react-dom/", path.join(root, "node_modules/react-dom/umd/")],
  ["/", path.join(root, "www/")],
];
const types = { ".html": "text/html", ".js": "application/javascript", ".json": "application/json", ".wasm": "application/wasm", ".css": "text/css", ".png": "image/png", ".svg": "image/svg+xml", ".woff2": "font/woff2", ".woff": "font/woff", ".ttf": "font/ttf", ".mcap": "application/octet-stream" };
http.createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, "http://x").pathname);
  res.setHeader("Access-Control-Allow-Origin", "*");
  res.setHeader("Access-Control-Allow-Headers", "Range");
  res.setHeader("Access-Control-Expose-Headers", "Content-Length, Content-Range, Accept-Ranges");
  res.setHeader("Accept-Ranges", "bytes");
  if (req.method === "OPTIONS") { res.writeHead(204); return res.end(); }
  const m = mounts.find(([p]) => url.startsWith(p));
  let file = path.join(m[1], url.slice(m[0].length) || "index.html");
  if (!file.startsWith(m[1]) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) { console.log("404", url); res.writeHead(404); return res.end("not found"); }
  const size = fs.statSync(file).size, type = types[path.extname(file)] ?? "application/octet-stream";
  const range = req.headers.range && req.headers.range.match(/bytes=(\d*)-(\d*)/);
  if (range) {
    let start = range[1] === "" ? size - Number(range[2]) : Number(range[1]);
    let end = range[1] !== "" && range[2] !== "" ? Math.min(Number(range[2]), size - 1) : size - 1;
    if (start >= size || start > end) { res.writeHead(416, { "Content-Range": `bytes */${size}` }); return res.end(); }
    res.writeHead(206, { "Content-Type": type, "Content-Length": end - start + 1, "Content-Range": `bytes ${start}-${end}/${size}` });
    if (req.method === "HEAD") return res.end();
    return fs.createReadStream(file, { start, end }).pipe(res);
  }
  res.writeHead(200, { "Content-Type": type, "Content-Length": size });
  if (req.method === "HEAD") return res.end();
  fs.createReadStream(file).pipe(res);
}).listen(Number(process.argv[2] ?? 8080), "127.0.0.1", () => console.log("listening", process.argv[2] ?? 8080));
