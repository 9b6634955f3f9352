// Reading just enough of a URDF in the page to let the user name the feet.
// The real import (merging fixed joints, inertias, sole outlines) is the
// core's `import_urdf`; this only lists `<link name>`s.
import type { SideName } from "../shared/schema";

export interface UrdfLinks {
  /** The `<robot name>`, if any. */
  robotName: string;
  /** Every `<link name>`, in document order. */
  links: string[];
}

/** Lists the links of a URDF document, or says why it is not one. */
export function listUrdfLinks(text: string): UrdfLinks | { error: string } {
  const doc = new DOMParser().parseFromString(text, "application/xml");
  const parseError = doc.getElementsByTagName("parsererror")[0];
  if (parseError !== undefined) {
    // Chromium puts the message in a <div> between two headings; Firefox in the first line.
    const message = (parseError.querySelector("div")?.textContent ?? parseError.textContent ?? "").trim().split("\n")[0] ?? "";
    return { error: `The file is not well-formed XML: ${message}`.trim() };
  }
  const robot = doc.documentElement;
  if (robot.tagName !== "robot") {
    return { error: `The root element is <${robot.tagName}>, not <robot>: this is not a URDF.` };
  }
  const links: string[] = [];
  for (const child of Array.from(robot.children)) {
    const name = child.getAttribute("name");
    if (child.tagName === "link" && name !== null && name !== "") links.push(name);
  }
  if (links.length === 0) return { error: "The URDF has no <link name=…> elements." };
  return { robotName: robot.getAttribute("name") ?? "", links };
}

/** Splits `l_ankle_roll`, `LeftFoot`, `foot.L` into lower-case words. */
function words(name: string): string[] {
  return name
    .replace(/([a-z0-9])([A-Z])/g, "$1 $2")
    .toLowerCase()
    .split(/[^a-z0-9]+/)
    .filter((word) => word !== "");
}

const SIDE_WORDS: Record<SideName, readonly string[]> = {
  left: ["left", "l", "lf", "ll", "lleg"],
  right: ["right", "r", "rf", "rl", "rleg"],
};

/** Foot-like words, best first. */
const FOOT_WORDS = ["sole", "foot", "ankle"] as const;

/**
 * The link most likely to be the given side's foot: a name with a side word
 * (`left`, `l`) and a foot word (`sole`, `foot`, `ankle`, preferred in that
 * order; the last such link in the file wins a tie, being the most distal).
 * Returns `undefined` if no name fits; the user chooses in any case.
 */
export function guessFootLink(links: readonly string[], side: SideName): string | undefined {
  let best: { link: string; rank: number } | undefined;
  for (const link of links) {
    const w = words(link);
    const sided = w.some((word) => SIDE_WORDS[side].includes(word)) || w.some((word) => word.startsWith(side));
    if (!sided) continue;
    const rank = FOOT_WORDS.findIndex((foot) => w.some((word) => word.startsWith(foot)));
    if (rank < 0) continue;
    if (best === undefined || rank <= best.rank) best = { link, rank };
  }
  return best?.link;
}
