// dom.js — the few DOM helpers every part of the page uses.

import { ApiError } from './api.js';

export const $ = (id) => document.getElementById(id);

/** Shows an error in words in its box (an ApiError says its status and field), or hides it. */
export function showError(el, err) {
  if (!err) {
    el.hidden = true;
    el.textContent = '';
    return;
  }
  el.hidden = false;
  el.textContent = err instanceof ApiError ? err.describe() : String(err.message || err);
  // the side column scrolls on its own: an error in it is brought into its view (the map's
  // own errors sit above the map, always in view)
  if (el.closest('.panels')) el.scrollIntoView({ block: 'nearest' });
}

export function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]);
}
