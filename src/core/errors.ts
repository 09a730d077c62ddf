/** Error text for messages shown to people (the page's message area, the command line). */

/**
 * The message of anything thrown: an Error's own message, or the thrown value as text (a
 * worker's error event, a rejected promise and a failed IndexedDB request need not throw Errors).
 */
export function errorMessage(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}
