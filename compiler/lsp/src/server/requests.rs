//! The requests the server answers, each from the document's current text.

use lsp_server::{ErrorCode, Request, Response};
use lsp_types::request::{
    CodeActionRequest, Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest,
    References, Request as _,
};
use lsp_types::{
    CodeActionOrCommand, CodeActionParams, CodeActionProviderCapability, CompletionOptions,
    CompletionParams, CompletionResponse, DocumentFormattingParams, DocumentSymbolParams,
    DocumentSymbolResponse, GotoDefinitionParams, GotoDefinitionResponse, Hover, HoverContents,
    HoverParams, HoverProviderCapability, MarkupContent, MarkupKind, OneOf, ReferenceParams,
    ServerCapabilities, TextDocumentSyncCapability, TextDocumentSyncKind, TextEdit,
};
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::Server;
use crate::lines::Lines;
use crate::{actions, completion, hover, navigate, symbols};

/// What the server can do, for the initialize handshake.
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec![" ".to_string()]),
            ..CompletionOptions::default()
        }),
        code_action_provider: Some(CodeActionProviderCapability::Simple(true)),
        ..ServerCapabilities::default()
    }
}

/// The response to `request`; an unknown method gets "method not found", bad parameters
/// "invalid params", never a crash.
pub fn answer(server: &mut Server<'_>, request: Request) -> Response {
    match request.method.as_str() {
        HoverRequest::METHOD => reply(request, |p: HoverParams| hover_at(server, p)),
        GotoDefinition::METHOD => reply(request, |p: GotoDefinitionParams| {
            let at = p.text_document_position_params;
            let found = navigate::definition(
                &mut server.workspace,
                server.host,
                &at.text_document.uri,
                at.position,
            );
            GotoDefinitionResponse::Array(found)
        }),
        References::METHOD => reply(request, |p: ReferenceParams| {
            let at = p.text_document_position;
            navigate::references(
                &mut server.workspace,
                server.host,
                &at.text_document.uri,
                at.position,
                p.context.include_declaration,
            )
        }),
        DocumentSymbolRequest::METHOD => reply(request, |p: DocumentSymbolParams| {
            let doc = server.workspace.get(&p.text_document.uri)?;
            let text = doc.text.clone();
            let analysis = doc.analysis();
            let file = analysis.file.as_ref()?;
            let outline = symbols::outline(file, &analysis.index, &Lines::new(&text));
            Some(DocumentSymbolResponse::Nested(outline))
        }),
        Formatting::METHOD => reply(request, |p: DocumentFormattingParams| {
            let doc = server.workspace.get(&p.text_document.uri)?;
            // Exactly `fcl fmt`; a text that does not parse is left alone.
            let formatted = fcl_lang::format_source(&doc.text).ok()?;
            let whole = Lines::new(&doc.text).whole();
            Some(if formatted == doc.text {
                Vec::new()
            } else {
                vec![TextEdit::new(whole, formatted)]
            })
        }),
        Completion::METHOD => reply(request, |p: CompletionParams| {
            let at = p.text_document_position;
            let doc = server.workspace.get(&at.text_document.uri)?;
            let offset = Lines::new(&doc.text).offset(at.position);
            Some(CompletionResponse::Array(completion::complete(
                &doc.text, offset,
            )))
        }),
        CodeActionRequest::METHOD => reply(request, |p: CodeActionParams| {
            let doc = server.workspace.get(&p.text_document.uri)?;
            let fixes = actions::quick_fixes(doc, &p.text_document.uri, p.range);
            Some(
                fixes
                    .into_iter()
                    .map(CodeActionOrCommand::CodeAction)
                    .collect::<Vec<_>>(),
            )
        }),
        _ => Response::new_err(
            request.id,
            ErrorCode::MethodNotFound as i32,
            format!("fcl lsp does not answer `{}`", request.method),
        ),
    }
}

fn hover_at(server: &mut Server<'_>, p: HoverParams) -> Option<Hover> {
    let at = p.text_document_position_params;
    let doc = server.workspace.get(&at.text_document.uri)?;
    let text = doc.text.clone();
    let lines = Lines::new(&text);
    let offset = lines.offset(at.position);
    let (span, markdown) = hover::hover(doc.analysis(), &text, offset)?;
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: markdown,
        }),
        range: Some(lines.range(span)),
    })
}

fn reply<P: DeserializeOwned, R: Serialize>(request: Request, f: impl FnOnce(P) -> R) -> Response {
    match serde_json::from_value::<P>(request.params) {
        Ok(params) => Response::new_ok(request.id, f(params)),
        Err(e) => Response::new_err(
            request.id,
            ErrorCode::InvalidParams as i32,
            format!("invalid parameters: {e}"),
        ),
    }
}
