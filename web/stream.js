// The WebSocket stream (/api/v1/stream): reconnects with exponential backoff and shows its
// state in the connection indicator.

import { API, ApiError, getJson, getToken } from "./api.js";

const STREAM_PROTOCOL = "ptzcov.v1";
const MIN_DELAY_MS = 500;
const MAX_DELAY_MS = 15000;

export class Stream {
  // onMessage(message) for every parsed message; onOpen() after each (re)connection.
  constructor({ onMessage, onOpen, indicator, indicatorText }) {
    this.onMessage = onMessage;
    this.onOpen = onOpen || (() => {});
    this.indicator = indicator;
    this.indicatorText = indicatorText;
    this.socket = null;
    this.delay = MIN_DELAY_MS;
    this.timer = 0;
    this.countdown = 0;
    this.stopped = true;
  }

  start() {
    this.stopped = false;
    this.delay = MIN_DELAY_MS;
    this.connect();
  }

  // A new token: drop the current socket and connect again at once.
  restart() {
    this.stop();
    this.start();
  }

  stop() {
    this.stopped = true;
    clearTimeout(this.timer);
    clearInterval(this.countdown);
    if (this.socket) {
      const s = this.socket;
      this.socket = null;
      s.onopen = s.onmessage = s.onclose = s.onerror = null;
      s.close();
    }
    this.show("closed", "not connected");
  }

  show(state, text) {
    this.indicator.dataset.state = state;
    this.indicatorText.textContent = text;
  }

  // The token goes in Sec-WebSocket-Protocol ("bearer.<token>"), which stays out of URLs and
  // access logs; one with characters a protocol name cannot hold goes as ?token= instead.
  // "ptzcov.v1" is offered first so that the server selects it: a handshake must echo one
  // offered protocol, and it must not be the one that carries the token.
  open() {
    const scheme = window.location.protocol === "https:" ? "wss:" : "ws:";
    const url = scheme + "//" + window.location.host + API + "/stream";
    const token = getToken();
    if (!token) return new WebSocket(url, [STREAM_PROTOCOL]);
    if (/^[A-Za-z0-9!#$%&'*+.^_`|~-]+$/.test(token)) {
      return new WebSocket(url, [STREAM_PROTOCOL, "bearer." + token]);
    }
    return new WebSocket(url + "?token=" + encodeURIComponent(token), [STREAM_PROTOCOL]);
  }

  connect() {
    clearInterval(this.countdown);
    this.show("connecting", "connecting…");
    let opened = false;
    const socket = this.open();
    this.socket = socket;
    socket.onopen = () => {
      opened = true;
      this.show("open", "live");
      this.onOpen();
    };
    socket.onmessage = (event) => {
      this.delay = MIN_DELAY_MS;  // a working connection resets the backoff
      let message;
      try {
        message = JSON.parse(event.data);
      } catch {
        return;  // not ours
      }
      this.onMessage(message);
    };
    socket.onclose = () => {
      if (this.socket !== socket) return;
      this.socket = null;
      if (this.stopped) return;
      if (opened) this.retry();
      else this.diagnose();
    };
    socket.onerror = () => {};  // onclose follows and reports it
  }

  // A browser tells nothing about a refused upgrade: ask the REST API whether the token is the
  // reason, and if so wait for a new one instead of retrying in vain.
  async diagnose() {
    try {
      await getJson("/state");
    } catch (e) {
      if (e instanceof ApiError && (e.status === 401 || e.status === 403)) {
        if (!this.stopped) this.show("unauthorized", "not authorized (" + e.status + ")");
        return;
      }
    }
    if (!this.stopped) this.retry();
  }

  retry() {
    const wait = Math.min(this.delay, MAX_DELAY_MS) * (0.8 + 0.4 * Math.random());
    this.delay = Math.min(this.delay * 2, MAX_DELAY_MS);
    const until = Date.now() + wait;
    const tick = () => {
      const s = Math.max(0, Math.ceil((until - Date.now()) / 1000));
      this.show("waiting", "disconnected — retrying in " + s + " s");
    };
    tick();
    this.countdown = setInterval(tick, 500);
    this.timer = setTimeout(() => {
      clearInterval(this.countdown);
      if (!this.stopped) this.connect();
    }, wait);
  }
}
