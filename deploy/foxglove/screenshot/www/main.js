// Minimal host for @foxglove/studio-base's App: in-memory app
// configuration and layout storage, the walk layout preloaded under the id "walk-layout", the
// MCAP data sources. Open with ?ds=remote-file&ds.url=...&layoutId=walk-layout&time=RFC3339.
(async () => {
  const fg = window;
  class MemoryConfig {
    constructor(values) { this.values = new Map(Object.entries(values)); this.listeners = new Map(); }
    get(key) { return this.values.get(key); }
    async set(key, value) { this.values.set(key, value); for (const cb of this.listeners.get(key) ?? []) cb(value); }
    addChangeListener(key, cb) { if (!this.listeners.has(key)) this.listeners.set(key, new Set()); this.listeners.get(key).add(cb); }
    removeChangeListener(key, cb) { this.listeners.get(key)?.delete(cb); }
  }
  class MemoryLayouts {
    constructor(layouts) { this.layouts = new Map(layouts.map((l) => [l.id, l])); }
    async list() { return [...this.layouts.values()]; }
    async get(_ns, id) { return this.layouts.get(id); }
    async put(_ns, layout) { this.layouts.set(layout.id, layout); return layout; }
    async delete(_ns, id) { this.layouts.delete(id); }
    async importLayouts() {}
    async migrateUnnamespacedLayouts() {}
  }
  const layoutData = await (await fetch("/walk-layout.json")).json();
  const layout = { id: "walk-layout", name: "walk-layout", permission: "CREATOR_WRITE",
    baseline: { data: layoutData, savedAt: new Date().toISOString() }, working: undefined, syncInfo: undefined };
  fg.installDevtoolsFormatters?.();
  fg.overwriteFetch?.();
  await fg.waitForFonts();
  await fg.initI18n();
  const props = {
    deepLinks: [window.location.href],
    dataSources: [new fg.McapLocalDataSourceFactory(), new fg.RemoteDataSourceFactory()],
    appConfiguration: new MemoryConfig({ colorScheme: "light", timezone: "UTC" }),
    layoutStorage: new MemoryLayouts([layout]),
    extensionLoaders: [],
    enableGlobalCss: true,
  };
  ReactDOM.render(React.createElement(fg.App, props), document.getElementById("root"));
  console.debug("App rendered");
})().catch((e) => console.error("host failed", e));
