// A stand-in for navigator.serial with the standard surface only
// (requestPort, getPorts, connect/disconnect events; a port with open,
// readable, writable, close, getInfo). It replays recorded dongle lines at
// their recorded pace. Installed with Playwright's addInitScript(fn, data):
// `data.requestError` and `data.openError` (DOMException names) make the
// picker or open() fail the way Chrome does. The replay itself comes from
// the binding `window.__fakeSerialReplay()` (support.mjs, packReplay): the
// lines' bytes, each line's end and its offset in ms, each base64. Tests
// drive it through window.__fakeSerial: unplug(), replug(), and read what
// the app asked for.
window.__installFakeSerial = function install(data) {
  // The whole replay as one byte array and tables of line ends and
  // offsets, outside the JavaScript heap: a real port's stream makes little
  // garbage and keeps nothing, and neither should its stand-in. It is
  // decoded a slice per task, so the stand-in makes no long task either.
  const decode = async (base64) => {
    const out = new Uint8Array((base64.length / 4) * 3);
    let length = 0;
    const SLICE = 1 << 20; // base64 characters, a multiple of 4
    for (let from = 0; from < base64.length; from += SLICE) {
      const binary = atob(base64.slice(from, from + SLICE));
      for (let i = 0; i < binary.length; i += 1) out[length + i] = binary.charCodeAt(i);
      length += binary.length;
      await new Promise((resolve) => setTimeout(resolve, 0));
    }
    return out.slice(0, length);
  };
  let bytes = new Uint8Array(0);
  let offsets = new Float64Array(0);
  let ends = new Uint32Array(0);
  const loaded = window.__fakeSerialReplay().then(async (packed) => {
    bytes = await decode(packed.bytes);
    ends = new Uint32Array((await decode(packed.ends)).buffer);
    offsets = new Float64Array((await decode(packed.offsets)).buffer);
    state.total = ends.length;
  });
  const { requestError, openError } = data;
  // A grant outlives a reload, as the browser's does (per tab here).
  const state = { requestOptions: null, baudRate: null, granted: sessionStorage.getItem('__fakeSerialGranted') === '1', opens: 0, closes: 0, position: 0 };

  class FakePort extends EventTarget {
    constructor() {
      super();
      this.readable = null;
      this.writable = new WritableStream({});
      this.timer = null;
    }
    getInfo() {
      return { usbVendorId: 0x2341, usbProductId: 0x0043 };
    }
    async open(options) {
      if (this.readable) throw new DOMException('The port is already open.', 'InvalidStateError');
      if (state.unplugged) throw new DOMException('The device has been lost.', 'NetworkError');
      if (openError) throw new DOMException('Failed to open serial port.', openError);
      await loaded;
      state.baudRate = options.baudRate;
      state.opens += 1;
      const started = performance.now();
      const base = state.position < ends.length ? offsets[state.position] : 0;
      this.readable = new ReadableStream({
        start: (controller) => {
          this.controller = controller;
          // A USB-like chunk every 10 ms: every line due by now.
          this.timer = setInterval(() => {
            const due = performance.now() - started + base;
            const from = state.position === 0 ? 0 : ends[state.position - 1];
            while (state.position < ends.length && offsets[state.position] <= due) {
              state.position += 1;
            }
            const to = state.position === 0 ? 0 : ends[state.position - 1];
            if (to > from) controller.enqueue(bytes.slice(from, to));
          }, 10);
        },
        cancel: () => clearInterval(this.timer),
      });
    }
    async close() {
      // As a real port: a stream still locked by its reader cannot be closed.
      if (this.readable && this.readable.locked) throw new TypeError("Failed to execute 'close' on 'SerialPort': Cannot cancel a locked stream");
      clearInterval(this.timer);
      this.readable = null;
      state.closes += 1;
    }
  }

  const port = new FakePort();
  const serial = new EventTarget();
  serial.requestPort = async (options) => {
    state.requestOptions = options ?? null;
    if (requestError) throw new DOMException('No port selected by the user.', requestError);
    state.granted = true;
    sessionStorage.setItem('__fakeSerialGranted', '1');
    return port;
  };
  serial.getPorts = async () => (state.granted && !state.unplugged ? [port] : []);
  state.unplug = () => {
    state.unplugged = true;
    clearInterval(port.timer);
    try {
      port.controller.error(new DOMException('The device has been lost.', 'NetworkError'));
    } catch (e) {}
    port.readable = null;
    serial.dispatchEvent(new Event('disconnect'));
  };
  state.replug = () => {
    state.unplugged = false;
    serial.dispatchEvent(new Event('connect'));
  };
  window.__fakeSerial = state;
  Object.defineProperty(Navigator.prototype, 'serial', { get: () => serial, configurable: true });
};
