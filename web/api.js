// The REST client: the bearer token (localStorage, or #token= in the URL), fetch with it, and
// the error banner that every failed request reports to.

const TOKEN_KEY = "ptzcov.token";
export const API = "/api/v1";

// A failed request: the API's {"error": {"code", "message", "field"}}, or a network failure
// (status 0).
export class ApiError extends Error {
  constructor(status, code, message, field) {
    super(message);
    this.status = status;
    this.code = code;
    this.field = field || "";
  }
}

let token = "";

// The demo prints a link with #token=...: take it, keep it, and drop it from the address bar
// so that it is not left in the history or shown on a shared screen.
export function initToken() {
  const fragment = new URLSearchParams(window.location.hash.replace(/^#/, ""));
  const fromUrl = fragment.get("token");
  if (fromUrl) {
    setToken(fromUrl);
    fragment.delete("token");
    const rest = fragment.toString();
    history.replaceState(null, "", window.location.pathname + window.location.search + (rest ? "#" + rest : ""));
  } else {
    try {
      token = localStorage.getItem(TOKEN_KEY) || "";
    } catch {
      token = "";  // storage disabled: the token lives for this page only
    }
  }
  return token;
}

export function getToken() {
  return token;
}

export function setToken(value) {
  token = (value || "").trim();
  try {
    if (token) localStorage.setItem(TOKEN_KEY, token);
    else localStorage.removeItem(TOKEN_KEY);
  } catch {
    // storage disabled: keep it in memory
  }
}

function authHeaders(extra) {
  const headers = new Headers(extra || {});
  if (token) headers.set("Authorization", "Bearer " + token);
  return headers;
}

async function errorFrom(response) {
  let code = "http_" + response.status;
  let message = response.statusText || "request failed";
  let field = "";
  try {
    const body = await response.json();
    if (body && body.error) {
      code = body.error.code || code;
      message = body.error.message || message;
      field = body.error.field || "";
    }
  } catch {
    // not JSON: keep the status line
  }
  return new ApiError(response.status, code, message, field);
}

async function send(method, path, body, accept) {
  const init = { method, headers: authHeaders(accept ? { Accept: accept } : {}), cache: "no-store" };
  if (body !== undefined) {
    init.headers.set("Content-Type", "application/json");
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(API + path, init);
  } catch (e) {
    throw new ApiError(0, "network", "cannot reach ptzcovd (" + e.message + ")", "");
  }
  if (!response.ok) throw await errorFrom(response);
  return response;
}

export async function getJson(path) {
  return (await send("GET", path, undefined, "application/json")).json();
}

export async function sendJson(method, path, body) {
  const response = await send(method, path, body, "application/json");
  if (response.status === 204) return null;
  const text = await response.text();
  return text ? JSON.parse(text) : null;
}

export async function getBlob(path, accept = "image/png") {
  return (await send("GET", path, undefined, accept)).blob();
}

// ---- the banner -----------------------------------------------------------------------------

const ROLE_HINT = {
  401: "the token is missing or not valid: enter one above",
  403: "this token's role may not do that (density, events, control and scans need operator; config and obstacles need admin)",
};

export function describe(error) {
  if (!(error instanceof ApiError)) return String(error && error.message ? error.message : error);
  if (error.status === 0) return error.message;
  const hint = ROLE_HINT[error.status];
  const field = error.field ? " [field " + error.field + "]" : "";
  return error.status + " " + error.code + ": " + error.message + field + (hint ? " — " + hint : "");
}

let banner = null;
let bannerText = null;
let bannerTimer = 0;

export function initBanner() {
  banner = document.getElementById("banner");
  bannerText = document.getElementById("banner-text");
  document.getElementById("banner-close").addEventListener("click", clearMessage);
}

// kind "error" stays until dismissed or replaced; "info" fades after a few seconds.
export function showMessage(text, kind = "error") {
  if (!banner) return;
  clearTimeout(bannerTimer);
  bannerText.textContent = text;
  banner.dataset.kind = kind;
  banner.hidden = false;
  if (kind === "info") bannerTimer = setTimeout(clearMessage, 4000);
}

export function showError(error, what) {
  showMessage((what ? what + ": " : "") + describe(error), "error");
}

export function clearMessage() {
  if (!banner) return;
  clearTimeout(bannerTimer);
  banner.hidden = true;
  bannerText.textContent = "";
}
