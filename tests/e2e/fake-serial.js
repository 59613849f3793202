// A stand-in for navigator.serial with the standard surface only
// (requestPort, getPorts, connect/disconnect events; a port with open,
// readable, writable, close, getInfo). It replays recorded dongle lines at
// their recorded pace. Installed with Playwright's addInitScript(fn, data):
// `data.lines` is [[offset_ms, "line\r\n"], ...]; `data.requestError` and
// `data.openError` (DOMException names) make the picker or open() fail the
// way Chrome does. Tests drive it through
// window.__fakeSerial: unplug(), replug(), and read what the app asked for.
window.__installFakeSerial = function install(data) {
  // The whole replay as one byte array and a table of line ends: a real
  // port's stream makes little garbage, and neither should its stand-in.
  const encoder = new TextEncoder();
  const offsets = new Float64Array(data.lines.length);
  const ends = new Uint32Array(data.lines.length);
  const bytes = encoder.encode(data.lines.map((l) => l[1]).join(''));
  let end = 0;
  data.lines.forEach(([offset, line], i) => {
    offsets[i] = offset;
    end += encoder.encode(line).length;
    ends[i] = end;
  });
  const count = data.lines.length;
  const { requestError, openError } = data;
  data = null;
  const state = { requestOptions: null, baudRate: null, granted: false, opens: 0, position: 0 };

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
      state.baudRate = options.baudRate;
      state.opens += 1;
      const started = performance.now();
      const base = state.position < count ? offsets[state.position] : 0;
      this.readable = new ReadableStream({
        start: (controller) => {
          this.controller = controller;
          // A USB-like chunk every 10 ms: every line due by now.
          this.timer = setInterval(() => {
            const due = performance.now() - started + base;
            const from = state.position === 0 ? 0 : ends[state.position - 1];
            while (state.position < count && offsets[state.position] <= due) {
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
      clearInterval(this.timer);
      this.readable = null;
    }
  }

  const port = new FakePort();
  const serial = new EventTarget();
  serial.requestPort = async (options) => {
    state.requestOptions = options ?? null;
    if (requestError) throw new DOMException('No port selected by the user.', requestError);
    state.granted = true;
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
  state.total = count;
  window.__fakeSerial = state;
  Object.defineProperty(Navigator.prototype, 'serial', { get: () => serial, configurable: true });
};
