// Starts `fcl lsp` (the path is the `fcl.server.path` setting) for .fcl files.
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("fcl").get("server.path", "fcl");
  const server = { command, args: ["lsp"] };
  client = new LanguageClient(
    "fcl",
    "fcl language server",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "fcl" }] }
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
